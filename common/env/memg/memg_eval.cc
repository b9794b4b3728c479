#include "common/env/memg/memg_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/util/text.h"

namespace lcerl::env::memg {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// A "nice" axis step (1, 2 or 5 times a power of ten) giving about `ticks` intervals over [0, span].
double NiceStep(double span, int ticks) {
  if (!(span > 0)) return 1.0;
  const double raw = span / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * power;
}

}  // namespace

SplitTotals EvaluateDays(MemgEnv& env, const std::vector<int>& days, const Policy& policy,
                         std::vector<MemgStepInfo>* hours) {
  const MemgParams& p = env.params();
  SplitTotals totals;
  double obs[kObsDim], action[kActionDim];
  float obs_f[kObsDim], action_f[kActionDim];
  double battery = 0.5 * (p.reset_soc_low + p.reset_soc_high), thermal = battery, chp = 0.0;
  for (int day : days) {
    env.ResetToDay(day, battery, thermal, chp, obs);
    DayTotals d;
    d.data_day = day;
    d.date = env.data().dates[day];
    for (;;) {
      for (int i = 0; i < kObsDim; ++i) obs_f[i] = static_cast<float>(obs[i]);
      policy(obs_f, action_f);
      for (int i = 0; i < kActionDim; ++i) action[i] = action_f[i];
      const StepResult r = env.Step(action, obs);
      const MemgStepInfo& s = env.last_step();
      if (hours != nullptr) hours->push_back(s);
      d.cost_usd += s.cost_usd;
      d.carbon_kg += s.carbon_kg;
      d.unmet_electricity_kwh += s.unmet_electricity_kwh();
      d.unmet_heat_kwh += s.unmet_heat_kwh;
      d.episode_return += r.reward;
      if (r.done()) break;
    }
    battery = d.battery_soc_end = env.battery_soc();
    thermal = d.thermal_soc_end = env.thermal_soc();
    chp = env.previous_chp_kw();
    totals.cost_kusd += d.cost_usd / 1000.0;
    totals.carbon_t += d.carbon_kg / 1000.0;
    totals.unmet_electricity_kwh += d.unmet_electricity_kwh;
    totals.unmet_heat_kwh += d.unmet_heat_kwh;
    totals.return_sum += d.episode_return;
    totals.days.push_back(std::move(d));
  }
  return totals;
}

SplitTotals EvaluateTestSplit(MemgEnv& env, const Policy& policy, std::vector<MemgStepInfo>* hours) {
  return EvaluateDays(env, env.split().test, policy, hours);
}

Status WriteDayCsv(const SplitTotals& totals, const std::string& path) {
  std::ofstream out(path);
  if (!out) return Status::IOError(path + ": cannot write");
  out << "order,data_day,date,cost_usd,carbon_kg,unmet_electricity_kwh,unmet_heat_kwh,return,cumulative_cost_kusd,"
         "battery_soc_end,thermal_soc_end\n";
  double cumulative = 0;
  for (size_t i = 0; i < totals.days.size(); ++i) {
    const DayTotals& d = totals.days[i];
    cumulative += d.cost_usd / 1000.0;
    out << i + 1 << ',' << d.data_day << ',' << d.date << ',' << Num(d.cost_usd) << ',' << Num(d.carbon_kg) << ','
        << Num(d.unmet_electricity_kwh) << ',' << Num(d.unmet_heat_kwh) << ',' << Num(d.episode_return) << ','
        << Num(cumulative) << ',' << Num(d.battery_soc_end) << ',' << Num(d.thermal_soc_end) << '\n';
  }
  out.close();
  if (!out) return Status::IOError(path + ": write failed");
  return Status::OK();
}

Status WriteCumulativeCostSvg(const std::vector<std::pair<std::string, const SplitTotals*>>& series,
                              const std::string& path) {
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
  constexpr double kWidth = 720, kHeight = 440, kLeft = 70, kRight = 20, kTop = 30, kBottom = 50;
  size_t days = 1;
  double top = 0;
  for (const auto& [label, totals] : series) {
    days = std::max(days, totals->days.size());
    top = std::max(top, totals->cost_kusd);
  }
  const double y_step = NiceStep(top, 6);
  const double y_max = std::max(y_step, std::ceil(top / y_step) * y_step);
  const double x_step = NiceStep(static_cast<double>(days), 8);
  auto x_of = [&](double day) { return kLeft + (kWidth - kLeft - kRight) * day / static_cast<double>(days); };
  auto y_of = [&](double v) { return kHeight - kBottom - (kHeight - kTop - kBottom) * v / y_max; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(kWidth) + "\" height=\"" + Num(kHeight) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Num(kWidth / 2) +
         "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">"
         "MEMG-v0 test split: cumulative cost</text>\n";
  for (double v = 0; v <= y_max + 1e-9 * y_max; v += y_step) {
    const std::string y = Num(y_of(v));
    svg += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kWidth - kRight) + "\" y1=\"" + y + "\" y2=\"" + y +
           "\" stroke=\"#ddd\"/>\n";
    char label[32];
    std::snprintf(label, sizeof label, "%g", v);
    svg +=
        "<text x=\"" + Num(kLeft - 6) + "\" y=\"" + Num(y_of(v) + 4) + "\" text-anchor=\"end\">" + label + "</text>\n";
  }
  for (double d = 0; d <= static_cast<double>(days) + 1e-9; d += x_step) {
    char label[32];
    std::snprintf(label, sizeof label, "%g", d);
    svg += "<text x=\"" + Num(x_of(d)) + "\" y=\"" + Num(kHeight - kBottom + 16) + "\" text-anchor=\"middle\">" +
           label + "</text>\n";
  }
  svg += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kWidth - kRight) + "\" y1=\"" + Num(kHeight - kBottom) +
         "\" y2=\"" + Num(kHeight - kBottom) + "\" stroke=\"black\"/>\n";
  svg += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kLeft) + "\" y1=\"" + Num(kTop) + "\" y2=\"" +
         Num(kHeight - kBottom) + "\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + Num((kLeft + kWidth - kRight) / 2) + "\" y=\"" + Num(kHeight - 12) +
         "\" text-anchor=\"middle\">test day</text>\n";
  svg += "<text transform=\"translate(18," + Num((kTop + kHeight - kBottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">cumulative cost (thousand $)</text>\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const char* colour = kColours[k % 6];
    std::string points = Num(x_of(0)) + "," + Num(y_of(0));
    double cumulative = 0;
    for (size_t i = 0; i < series[k].second->days.size(); ++i) {
      cumulative += series[k].second->days[i].cost_usd / 1000.0;
      points += " " + Num(x_of(static_cast<double>(i + 1))) + "," + Num(y_of(cumulative));
    }
    svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"2\" points=\"" + points +
           "\"/>\n";
    const double ly = kTop + 10 + 18.0 * static_cast<double>(k);
    svg += "<line x1=\"" + Num(kLeft + 12) + "\" x2=\"" + Num(kLeft + 36) + "\" y1=\"" + Num(ly) + "\" y2=\"" +
           Num(ly) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>\n";
    char total[48];
    std::snprintf(total, sizeof total, " (%.2f k$)", series[k].second->cost_kusd);
    svg += "<text x=\"" + Num(kLeft + 42) + "\" y=\"" + Num(ly + 4) + "\">" + XmlEscape(series[k].first) + total +
           "</text>\n";
  }
  svg += "</svg>\n";
  std::ofstream out(path);
  if (!out) return Status::IOError(path + ": cannot write");
  out << svg;
  out.close();
  if (!out) return Status::IOError(path + ": write failed");
  return Status::OK();
}

std::string SplitTotalsJson(const SplitTotals& t, const std::string& policy, const std::string& data_source) {
  return "{\"task\":\"MEMG-v0\",\"split\":\"test\",\"policy\":" + JsonString(policy) +
         ",\"days\":" + std::to_string(t.days.size()) + ",\"cost_kusd\":" + Num(t.cost_kusd) +
         ",\"carbon_t\":" + Num(t.carbon_t) + ",\"unmet_electricity_kwh\":" + Num(t.unmet_electricity_kwh) +
         ",\"unmet_heat_kwh\":" + Num(t.unmet_heat_kwh) +
         ",\"unmet_energy_kwh\":" + Num(t.unmet_electricity_kwh + t.unmet_heat_kwh) +
         ",\"return\":" + Num(t.return_sum) + ",\"data\":" + JsonString(data_source) + "}";
}

}  // namespace lcerl::env::memg
