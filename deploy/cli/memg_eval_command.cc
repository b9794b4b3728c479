#include "deploy/cli/memg_eval_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config/config.h"
#include "common/env/memg/memg_baseline.h"
#include "common/env/memg/memg_eval.h"
#include "common/episode/task_options.h"
#include "common/io/svg_chart.h"
#include "common/nn/actor_file.h"
#include "common/nn/mlp.h"
#include "common/util/args.h"
#include "common/util/text.h"

namespace lcerl {
namespace {

using env::memg::MemgStepInfo;

// A day's electric dispatch (the hours of one test day, in order): the supply by source stacked (PV, CHP, battery
// discharge, grid import, shortfall), and two lines, the load and everything supplied is used for (load plus
// battery charging, export and spill), which by the electric balance meet the stack's top.
io::LineChart DispatchChart(const std::vector<MemgStepInfo>& day, const std::string& title) {
  io::LineChart chart;
  chart.title = title;
  chart.x_label = "hour of the day";
  chart.y_label = "electric power (kW)";
  chart.integer_x = true;
  struct Source {
    const char* label;
    double (*kw)(const MemgStepInfo&);
  };
  const Source sources[] = {
      {"PV", [](const MemgStepInfo& h) { return h.pv_kw; }},
      {"CHP", [](const MemgStepInfo& h) { return h.chp_kw; }},
      {"battery discharge", [](const MemgStepInfo& h) { return h.battery_discharge_kw; }},
      {"grid import", [](const MemgStepInfo& h) { return std::max(0.0, h.grid_kw); }},
      {"unserved (shortfall)", [](const MemgStepInfo& h) { return h.electricity_shortfall_kwh; }},
  };
  std::vector<double> stack(day.size(), 0.0);
  for (const Source& source : sources) {
    io::ChartSeries area{source.label, {}, {}, {}, io::SeriesStyle::kArea, {}};
    for (size_t t = 0; t < day.size(); ++t) {
      area.x.push_back(day[t].hour);
      area.base.push_back(stack[t]);
      stack[t] += source.kw(day[t]);
      area.y.push_back(stack[t]);
    }
    chart.series.push_back(std::move(area));
  }
  io::ChartSeries load{"electric load", {}, {}, {}}, uses{"load + charging + export + spill", {}, {}, {}};
  for (const MemgStepInfo& h : day) {
    load.x.push_back(h.hour), load.y.push_back(h.elec_load_kw);
    uses.x.push_back(h.hour);
    uses.y.push_back(h.elec_load_kw + h.battery_charge_kw + std::max(0.0, -h.grid_kw) + h.electricity_spill_kwh);
  }
  chart.series.push_back(std::move(load));
  chart.series.push_back(std::move(uses));
  return chart;
}

// The two stores' state of charge after each hour of the day.
io::LineChart SocChart(const std::vector<MemgStepInfo>& day, const std::string& title) {
  io::LineChart chart;
  chart.title = title;
  chart.x_label = "hour of the day";
  chart.y_label = "state of charge (fraction of capacity)";
  chart.integer_x = true;
  io::ChartSeries battery{"battery", {}, {}, {}}, thermal{"thermal store", {}, {}, {}};
  for (const MemgStepInfo& h : day) {
    battery.x.push_back(h.hour), battery.y.push_back(h.battery_soc);
    thermal.x.push_back(h.hour), thermal.y.push_back(h.thermal_soc);
  }
  chart.series = {std::move(battery), std::move(thermal)};
  return chart;
}

}  // namespace

int RunMemgSplitEval(const MemgEvalArgs& a) {
  using namespace env::memg;
  const char* cmd = "lcerl eval";
  if (!a.task.empty() && a.task != kMemgTaskName)
    return UsageError(cmd, Status::InvalidArgument("--split/--baseline: only MEMG-v0 has splits, task is " + a.task));
  if (a.split != "test")
    return UsageError(cmd,
                      Status::InvalidArgument("--split must be test (MEMG-v0's held-out days), got '" + a.split + "'"));
  if (a.actor_path.empty() == a.baseline.empty())
    return UsageError(cmd, Status::InvalidArgument("give exactly one of --actor FILE and --baseline rule"));
  if (!a.baseline.empty() && a.baseline != "rule")
    return UsageError(cmd, Status::InvalidArgument("--baseline must be rule, got '" + a.baseline + "'"));

  std::vector<std::string> overrides = a.overrides;
  overrides.push_back(std::string("task.name=") + kMemgTaskName);
  StatusOr<config::RunConfig> config = config::LoadRunConfig(a.config_path, overrides);
  if (!config.ok()) return UsageError(cmd, config.status());
  const env::TaskOptions options = episode::TaskOptionsFromConfig(config->task());
  StatusOr<std::unique_ptr<MemgEnv>> env = MemgEnv::Make(options.memg.value_or(kDefaultMemgParams));
  if (!env.ok()) return UsageError(cmd, env.status());
  MemgEnv& e = **env;

  std::vector<MemgStepInfo> hours;  // of the policy evaluated: the actor, or the rule-based dispatcher
  const SplitTotals rule = EvaluateTestSplit(e, RuleBasedPolicy(e), a.actor_path.empty() ? &hours : nullptr);
  SplitTotals totals = rule;
  std::string label = "rule-based dispatcher";
  if (!a.actor_path.empty()) {
    auto actor = nn::LoadActor(a.actor_path);
    if (!actor.ok()) return spdlog::error("{}", actor.status().ToString()), 1;
    if (actor->shape.input_dim() != kObsDim || actor->shape.output_dim() != kActionDim)
      return UsageError(
          cmd, Status::InvalidArgument(a.actor_path + ": actor is " + std::to_string(actor->shape.input_dim()) +
                                       " -> " + std::to_string(actor->shape.output_dim()) + ", MEMG-v0 needs " +
                                       std::to_string(kObsDim) + " -> " + std::to_string(kActionDim)));
    nn::Mlp<float> mlp(actor->shape, 1);
    totals = EvaluateTestSplit(
        e,
        [&](const float* obs, float* action) {
          const float* out = mlp.Forward(actor->params.data(), obs, 1, kObsDim);
          std::copy(out, out + kActionDim, action);
        },
        &hours);
    label = a.actor_path;
  }
  std::string json = SplitTotalsJson(totals, label, e.data().source);
  if (!a.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.out_dir, ec);
    if (ec) return spdlog::error("{}: cannot create: {}", a.out_dir, ec.message()), 1;
    const std::string csv = a.out_dir + "/memg_test_days.csv", svg = a.out_dir + "/memg_test_cost.svg";
    if (Status s = WriteDayCsv(totals, csv); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
    std::vector<std::pair<std::string, const SplitTotals*>> series = {
        {a.actor_path.empty() ? "rule-based" : "actor", &totals}};
    if (!a.actor_path.empty()) series.push_back({"rule-based", &rule});
    if (Status s = WriteCumulativeCostSvg(series, svg); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
    // The first test day's dispatch, hour by hour.
    const std::vector<MemgStepInfo> first_day(hours.begin(), hours.begin() + std::min<size_t>(hours.size(), 24));
    const std::string day_title = std::string(a.actor_path.empty() ? "Rule-based" : "Actor") + ", " +
                                  (totals.days.empty() ? "" : totals.days.front().date) + " (first test day)";
    const std::string dispatch = a.out_dir + "/memg_dispatch.svg", soc = a.out_dir + "/memg_soc.svg";
    for (const auto& [path, chart] : {std::pair{dispatch, DispatchChart(first_day, day_title + ": electric supply")},
                                      std::pair{soc, SocChart(first_day, day_title + ": storage")}})
      if (Status s = WriteTextFileAtomically(path, io::RenderSvg(chart)); !s.ok())
        return spdlog::error("{}", s.ToString()), 1;
    json.pop_back();  // the closing brace: add where the files are
    json += ",\"per_day_csv\":\"" + csv + "\",\"cumulative_cost_svg\":\"" + svg + "\",\"dispatch_svg\":\"" +
            dispatch + "\",\"soc_svg\":\"" + soc + "\"}";
    std::ofstream(a.out_dir + "/memg_test.json") << json << "\n";
  }
  std::printf("%s\n", json.c_str());
  return 0;
}

}  // namespace lcerl
