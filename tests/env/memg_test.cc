// Tests of MEMG-v0 (common/env/memg): registry entry and options, energy balance and SOC bounds under random
// actions, storage projection at both bounds, cost and carbon of hand-made hours, the CSV loader's errors, the
// synthetic year's determinism and shape, the day split, the reproducible test-split evaluation, and the run
// config's task.memg defaults and checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/config/memg_config.h"
#include "common/env/memg/memg_baseline.h"
#include "common/env/memg/memg_data.h"
#include "common/env/memg/memg_env.h"
#include "common/env/memg/memg_eval.h"
#include "common/env/registry.h"

namespace lcerl::env::memg {
namespace {

std::unique_ptr<MemgEnv> MakeMemg(const MemgParams& p = kDefaultMemgParams) {
  StatusOr<std::unique_ptr<MemgEnv>> env = MemgEnv::Make(p);
  EXPECT_TRUE(env.ok()) << env.status().ToString();
  return env.ok() ? std::move(*env) : nullptr;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("memg_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

// rows hourly rows from 2023-03-01 00:00 with the given per-row columns (a generator of valid files).
std::string CsvText(int rows, bool with_co2 = true) {
  std::string text = with_co2 ? "timestamp,pv_norm,elec_load_kw,heat_load_kw,price_buy,price_sell,grid_co2\n"
                              : "timestamp,pv_norm,elec_load_kw,heat_load_kw,price_buy,price_sell\n";
  for (int i = 0; i < rows; ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "2023-03-%02d %02d:00,%.3f,%d,%d,0.10,0.05%s\n", 1 + i / 24, i % 24,
                  (i % 24 >= 6 && i % 24 < 18) ? 0.5 : 0.0, 1500 + 10 * (i % 24), 800, with_co2 ? ",0.5" : "");
    text += line;
  }
  return text;
}

TEST(MemgRegistry, SpecAndOptions) {
  std::vector<std::string> names = RegisteredTaskNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "MEMG-v0"), names.end());
  EXPECT_TRUE(IsRegisteredTask("MEMG-v0"));
  StatusOr<TaskSpec> spec = DescribeTask("MEMG-v0");
  ASSERT_TRUE(spec.ok()) << spec.status().ToString();
  EXPECT_EQ(spec->obs_dim, 11);
  EXPECT_EQ(spec->action_dim, 4);
  EXPECT_EQ(spec->max_episode_steps, 24);
  EXPECT_EQ(spec->action_low, std::vector<double>(4, -1.0));
  EXPECT_EQ(spec->action_high, std::vector<double>(4, 1.0));
  EXPECT_EQ(spec->nq, 0);

  TaskOptions mujoco_option;
  mujoco_option.ctrl_cost_weight = 0.1;
  EXPECT_EQ(MakeEnv("MEMG-v0", mujoco_option).status().code(), Status::Code::kInvalidArgument);
  TaskOptions memg_on_hopper;
  memg_on_hopper.memg = kDefaultMemgParams;
  EXPECT_EQ(DescribeTask("Hopper-v4", memg_on_hopper).status().code(), Status::Code::kInvalidArgument);
  TaskOptions bad;
  bad.memg = kDefaultMemgParams;
  bad.memg->battery.soc_min = 0.95;
  StatusOr<std::unique_ptr<Env>> made = MakeEnv("MEMG-v0", bad);
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.status().message().find("battery_soc_min"), std::string::npos) << made.status().message();
  bad.memg = kDefaultMemgParams;
  bad.memg->train_days = 300;  // 300 + 125 > 365
  made = MakeEnv("MEMG-v0", bad);
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.status().message().find("365 days"), std::string::npos) << made.status().message();
}

// Electric and heat balances, the SOC equation and SOC bounds, checked after every step.
void CheckHour(const MemgParams& p, const MemgStepInfo& s, double battery_before, double thermal_before) {
  const double tol = 1e-6;
  EXPECT_NEAR(s.pv_kw + s.chp_kw + s.battery_discharge_kw + s.grid_kw + s.electricity_shortfall_kwh,
              s.elec_load_kw + s.battery_charge_kw + s.electricity_spill_kwh, tol);
  EXPECT_NEAR(s.chp_heat_kw + s.boiler_heat_kw + s.thermal_discharge_kw + s.unmet_heat_kwh,
              s.heat_load_kw + s.thermal_charge_kw + s.dumped_heat_kwh, tol);
  EXPECT_GE(s.grid_kw, -p.grid_export_max_kw);
  EXPECT_LE(s.grid_kw, p.grid_import_max_kw);
  EXPECT_TRUE(s.battery_charge_kw == 0 || s.battery_discharge_kw == 0);
  EXPECT_LE(s.battery_charge_kw + s.battery_discharge_kw, p.battery.power_kw + tol);
  EXPECT_LE(s.thermal_charge_kw + s.thermal_discharge_kw, p.thermal.power_kw + tol);
  // Storage change = what entered minus what left, after losses (spec "Dynamics").
  const StorageParams& b = p.battery;
  EXPECT_NEAR((s.battery_soc - battery_before * (1 - b.loss_per_hour)) * b.capacity_kwh,
              b.efficiency * s.battery_charge_kw - s.battery_discharge_kw / b.efficiency, tol);
  const StorageParams& t = p.thermal;
  EXPECT_NEAR((s.thermal_soc - thermal_before * (1 - t.loss_per_hour)) * t.capacity_kwh,
              t.efficiency * s.thermal_charge_kw - s.thermal_discharge_kw / t.efficiency, tol);
  EXPECT_GE(s.battery_soc, b.soc_min);
  EXPECT_LE(s.battery_soc, b.soc_max);
  EXPECT_GE(s.thermal_soc, t.soc_min);
  EXPECT_LE(s.thermal_soc, t.soc_max);
  EXPECT_GE(s.unmet_heat_kwh, 0);
  EXPECT_GE(s.electricity_shortfall_kwh, 0);
  EXPECT_NEAR(s.gas_kwh, s.chp_kw / p.chp_electric_efficiency + s.boiler_heat_kw / p.boiler_efficiency, tol);
}

void RandomEpisodes(const MemgParams& p, uint64_t seed, int episodes, double action_range, double* shortfall) {
  std::unique_ptr<MemgEnv> env = MakeMemg(p);
  ASSERT_NE(env, nullptr);
  Rng rng = Rng::Stream(seed, "memg-test-actions");
  Rng reset = Rng::Stream(seed, "env-reset");
  double obs[kObsDim], action[kActionDim];
  for (int e = 0; e < episodes; ++e) {
    env->Reset(reset, obs);
    for (int h = 0;; ++h) {
      for (double& a : action) a = rng.Uniform(-action_range, action_range);
      // Every few hours, push every device to a bound, so that the projections are exercised.
      if (h % 5 == 0)
        for (double& a : action) a = rng.Uniform01() < 0.5 ? -action_range : action_range;
      const double battery = env->battery_soc(), thermal = env->thermal_soc();
      StepResult r = env->Step(action, obs);
      CheckHour(p, env->last_step(), battery, thermal);
      for (double v : obs) ASSERT_TRUE(std::isfinite(v));
      ASSERT_TRUE(std::isfinite(r.reward));
      *shortfall += env->last_step().unmet_electricity_kwh();
      EXPECT_FALSE(r.terminated);
      EXPECT_EQ(r.truncated, h == 23);
      if (r.done()) break;
    }
    EXPECT_EQ(env->elapsed_steps(), 24);
  }
}

TEST(MemgEnv, EnergyBalanceAndSocBoundsUnderRandomActions) {
  double unmet = 0;
  RandomEpisodes(kDefaultMemgParams, 1, 200, 1.0, &unmet);
  // Out-of-range actions are held at the device limits.
  RandomEpisodes(kDefaultMemgParams, 2, 50, 5.0, &unmet);
  // Tight grid limits: the balance must still close, now through unmet electricity at both limits.
  MemgParams tight = kDefaultMemgParams;
  tight.grid_import_max_kw = 600;
  tight.grid_export_max_kw = 200;
  double tight_unmet = 0;
  RandomEpisodes(tight, 3, 100, 1.0, &tight_unmet);
  EXPECT_GT(tight_unmet, 0);
}

TEST(MemgEnv, ProjectionAtBothBounds) {
  const StorageParams& b = kDefaultMemgParams.battery;
  // Full: a full charge request is cut to what makes up the hour's loss; SOC stays at the maximum.
  double p = ProjectStoragePower(b, b.soc_max, b.power_kw);
  EXPECT_NEAR(p, b.loss_per_hour * b.soc_max * b.capacity_kwh / b.efficiency, 1e-9);
  EXPECT_NEAR(NextSoc(b, b.soc_max, p), b.soc_max, 1e-12);
  // Empty: a full discharge request becomes the small charge that holds SOC at the minimum.
  p = ProjectStoragePower(b, b.soc_min, -b.power_kw);
  EXPECT_GE(p, 0);
  EXPECT_NEAR(p, b.loss_per_hour * b.soc_min * b.capacity_kwh / b.efficiency, 1e-9);
  EXPECT_NEAR(NextSoc(b, b.soc_min, p), b.soc_min, 1e-12);
  // Near a bound, the request is cut exactly to the bound; in the middle it is only cut by the power limit.
  p = ProjectStoragePower(b, 0.85, b.power_kw);
  EXPECT_LT(p, b.power_kw);
  EXPECT_NEAR(NextSoc(b, 0.85, p), b.soc_max, 1e-12);
  p = ProjectStoragePower(b, 0.15, -b.power_kw);
  EXPECT_GT(p, -b.power_kw);
  EXPECT_NEAR(NextSoc(b, 0.15, p), b.soc_min, 1e-12);
  EXPECT_EQ(ProjectStoragePower(b, 0.5, 2 * b.power_kw), b.power_kw);
  EXPECT_EQ(ProjectStoragePower(b, 0.5, -2 * b.power_kw), -b.power_kw);

  // Through the env: hold both stores at each bound for a day with the extreme action.
  std::unique_ptr<MemgEnv> env = MakeMemg();
  ASSERT_NE(env, nullptr);
  double obs[kObsDim];
  for (double sign : {1.0, -1.0}) {
    const double start = sign > 0 ? 0.9 : 0.1;
    env->ResetToDay(env->split().train[0], start, start, 0, obs);
    const double action[kActionDim] = {1.0, 1.0, sign, sign};  // CHP and boiler on: heat to charge with
    for (int h = 0; h < 24; ++h) {
      env->Step(action, obs);
      EXPECT_NEAR(env->battery_soc(), start, 1e-12);
      EXPECT_NEAR(env->thermal_soc(), start, 1e-12);
    }
  }
}

TEST(MemgEnv, CostAndCarbonOfHandMadeHours) {
  // Hour 0: PV 0.25 * 2000 = 500 kW, load 3000 kW, heat 1000 kW, buy 0.10, sell 0.05, grid CO2 0.5.
  // Hour 1: PV 2000 kW, load 500 kW, no heat, buy 0.06, sell 0.03.
  std::string text =
      "timestamp,pv_norm,elec_load_kw,heat_load_kw,price_buy,price_sell,grid_co2\n"
      "2023-06-01 00:00,0.25,3000,1000,0.10,0.05,0.5\n"
      "2023-06-01 01:00,1,500,0,0.06,0.03,0.5\n";
  for (int h = 2; h < 48; ++h) {
    char line[96];
    std::snprintf(line, sizeof line, "2023-06-%02d %02d:00,0,1000,500,0.1,0.05,0.5\n", 1 + h / 24, h % 24);
    text += line;
  }
  MemgParams p = kDefaultMemgParams;
  p.data_csv = WriteFile("hand.csv", text);
  p.train_days = 1;
  p.test_days = 1;
  std::unique_ptr<MemgEnv> env = MakeMemg(p);
  ASSERT_NE(env, nullptr);
  double obs[kObsDim];
  env->ResetToDay(0, 0.5, 0.5, 0, obs);
  EXPECT_DOUBLE_EQ(obs[2], 0.25);
  EXPECT_DOUBLE_EQ(obs[8], 0.5);

  // CHP at half (1000 kW, heat 1000 * 0.45 / 0.35), boiler off, battery charges 500, thermal store charges 500.
  const double a1[kActionDim] = {0.0, -1.0, 1.0, 1.0};
  StepResult r = env->Step(a1, obs);
  const MemgStepInfo& s = env->last_step();
  EXPECT_NEAR(s.chp_kw, 1000, 1e-9);
  EXPECT_NEAR(s.grid_kw, 3000 + 500 - 500 - 1000, 1e-9);  // load + charge - PV - CHP = 2000 imported
  const double gas1 = 1000 / 0.35;
  const double unmet_heat1 = 1000 - (1000 * 0.45 / 0.35 - 500);
  EXPECT_NEAR(s.unmet_heat_kwh, unmet_heat1, 1e-9);
  const double cost1 = 0.10 * 2000 + 0.03 * gas1 + 0.01 * 1000 + 0.005 * 0 + 0.005 * 500;
  const double carbon1 = 0.5 * 2000 + 0.202 * gas1;
  EXPECT_NEAR(s.cost_usd, cost1, 1e-9);
  EXPECT_NEAR(s.carbon_kg, carbon1, 1e-9);
  EXPECT_NEAR(r.reward, -(cost1 + 0.03 * carbon1 + 1.0 * unmet_heat1) / 1000, 1e-12);
  EXPECT_NEAR(s.battery_soc, 0.5 * 0.999 + 0.95 * 500 / 2000, 1e-12);
  EXPECT_NEAR(s.thermal_soc, 0.5 * 0.99 + 0.9 * 500 / 2000, 1e-12);

  // CHP full (2000 kW), boiler full, battery and store discharge 500: 4000 kW exported at the sell price.
  const double a2[kActionDim] = {1.0, 1.0, -1.0, -1.0};
  r = env->Step(a2, obs);
  const MemgStepInfo& t = env->last_step();
  EXPECT_NEAR(t.grid_kw, 500 - 500 - 2000 - 2000, 1e-9);
  const double gas2 = 2000 / 0.35 + 3000 / 0.9;
  const double cost2 = -0.03 * 4000 + 0.03 * gas2 + 0.01 * 2000 + 0.005 * 3000 + 0.005 * 500;
  const double carbon2 = 0.202 * gas2;  // no import: no grid carbon
  EXPECT_NEAR(t.cost_usd, cost2, 1e-9);
  EXPECT_NEAR(t.carbon_kg, carbon2, 1e-9);
  EXPECT_NEAR(t.dumped_heat_kwh, 2000 * 0.45 / 0.35 + 3000 + 500, 1e-9);
  EXPECT_EQ(t.unmet_heat_kwh, 0);
  EXPECT_NEAR(r.reward, -(cost2 + 0.03 * carbon2) / 1000, 1e-12);
  std::filesystem::remove(p.data_csv);
}

void ExpectRejected(const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = WriteFile(name, text);
  StatusOr<MemgSeries> s = LoadMemgCsv(path);
  ASSERT_FALSE(s.ok()) << name << " was accepted";
  EXPECT_EQ(s.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.status().message().find(path), std::string::npos) << s.status().message();
  for (const std::string& part : parts)
    EXPECT_NE(s.status().message().find(part), std::string::npos) << name << ": " << s.status().message();
  std::filesystem::remove(path);
}

std::string ReplaceLine(const std::string& text, int line, const std::string& with) {  // 1-based
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
    lines.push_back(text.substr(start, nl - start));
  std::string out;
  for (int i = 0; i < static_cast<int>(lines.size()); ++i)
    if (i + 1 != line || !with.empty()) out += (i + 1 == line ? with : lines[i]) + "\n";
  return out;
}

TEST(MemgData, CsvLoaderAcceptsGoodFiles) {
  const std::string path = WriteFile("good.csv", CsvText(48));
  StatusOr<MemgSeries> s = LoadMemgCsv(path);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->days(), 2);
  EXPECT_EQ(s->dates, (std::vector<std::string>{"2023-03-01", "2023-03-02"}));
  EXPECT_EQ(s->grid_co2.size(), 48u);
  EXPECT_DOUBLE_EQ(s->elec_load_kw[25], 1510);
  StatusOr<MemgSeries> no_co2 = ParseMemgCsv(CsvText(24, false), "x.csv");
  ASSERT_TRUE(no_co2.ok()) << no_co2.status().ToString();
  EXPECT_TRUE(no_co2->grid_co2.empty());
  // Column order is free, CRLF line ends and extra columns are accepted.
  StatusOr<MemgSeries> shuffled = ParseMemgCsv(
      "price_sell,note,price_buy,heat_load_kw,elec_load_kw,pv_norm,timestamp\r\n" +
          [] {
            std::string rows;
            for (int h = 0; h < 24; ++h)
              rows += "0.05,x,0.1,700,1200,0," + std::string("2023-01-01T") + (h < 10 ? "0" : "") + std::to_string(h) +
                      ":00:00\r\n";
            return rows;
          }(),
      "y.csv");
  ASSERT_TRUE(shuffled.ok()) << shuffled.status().ToString();
  EXPECT_DOUBLE_EQ(shuffled->heat_load_kw[3], 700);
  // A spreadsheet's "CSV UTF-8" export begins with a byte-order mark; the header is still found.
  StatusOr<MemgSeries> with_bom = ParseMemgCsv("\xEF\xBB\xBF" + CsvText(24), "bom.csv");
  ASSERT_TRUE(with_bom.ok()) << with_bom.status().ToString();
  EXPECT_EQ(with_bom->dates, std::vector<std::string>{"2023-03-01"});
  std::filesystem::remove(path);
}

TEST(MemgData, CsvLoaderRejectsEachKindOfBadFile) {
  const std::string good = CsvText(48);
  ExpectRejected("missing_column.csv",
                 ReplaceLine(good, 1, "timestamp,pv_norm,elec_load_kw,price_buy,price_sell,grid_co2"),
                 {":1:", "missing column 'heat_load_kw'"});
  ExpectRejected("gap.csv", ReplaceLine(good, 5, ""), {":5:", "'timestamp'", "2023-03-01 04:00", "gap"});
  ExpectRejected("duplicate.csv", ReplaceLine(good, 5, "2023-03-01 02:00,0,1530,800,0.10,0.05,0.5"),
                 {":5:", "2023-03-01 02:00", "duplicate"});
  ExpectRejected("bad_value.csv", ReplaceLine(good, 10, "2023-03-01 08:00,0.5,abc,800,0.10,0.05,0.5"),
                 {":10:", "column 'elec_load_kw'", "'abc'", "not a number"});
  ExpectRejected("nan_value.csv", ReplaceLine(good, 10, "2023-03-01 08:00,0.5,1580,800,nan,0.05,0.5"),
                 {":10:", "column 'price_buy'"});
  ExpectRejected("pv_range.csv", ReplaceLine(good, 12, "2023-03-01 10:00,1.5,1600,800,0.10,0.05,0.5"),
                 {":12:", "column 'pv_norm'", "[0, 1]"});
  ExpectRejected("negative_load.csv", ReplaceLine(good, 12, "2023-03-01 10:00,0.5,1600,-3,0.10,0.05,0.5"),
                 {":12:", "column 'heat_load_kw'", ">= 0"});
  ExpectRejected("short_row.csv", ReplaceLine(good, 7, "2023-03-01 05:00,0,1550,800,0.10"),
                 {":7:", "5 fields", "header has 7"});
  ExpectRejected("bad_stamp.csv", ReplaceLine(good, 3, "2023-03-01 01:30,0,1510,800,0.10,0.05,0.5"),
                 {":3:", "column 'timestamp'", "01:30"});
  ExpectRejected("stamp_junk.csv", ReplaceLine(good, 3, "2023-03-01 01:00junk,0,1510,800,0.10,0.05,0.5"),
                 {":3:", "column 'timestamp'", "01:00junk"});
  ExpectRejected("stamp_seconds_junk.csv", ReplaceLine(good, 3, "2023-03-01 01:00:00x,0,1510,800,0.10,0.05,0.5"),
                 {":3:", "column 'timestamp'"});
  ExpectRejected("huge_load.csv", ReplaceLine(good, 12, "2023-03-01 10:00,0.5,1e300,800,0.10,0.05,0.5"),
                 {":12:", "column 'elec_load_kw'", "1e300", "out of range"});
  ExpectRejected("huge_price.csv", ReplaceLine(good, 12, "2023-03-01 10:00,0.5,1600,800,-2e9,0.05,0.5"),
                 {":12:", "column 'price_buy'", "out of range"});
  ExpectRejected("late_start.csv", CsvText(48).substr(0, 0) + ReplaceLine(good, 2, ""), {":2:", "00:00"});
  ExpectRejected("row_count.csv", CsvText(47), {"47 data rows", "multiple of 24"});
  ExpectRejected("empty.csv", "", {"header"});
  ExpectRejected("header_only.csv", "timestamp,pv_norm,elec_load_kw,heat_load_kw,price_buy,price_sell\n",
                 {"no data rows"});
  StatusOr<MemgSeries> missing = LoadMemgCsv("/nonexistent/memg.csv");
  EXPECT_EQ(missing.status().code(), Status::Code::kIOError);
  EXPECT_NE(missing.status().message().find("/nonexistent/memg.csv"), std::string::npos);
  // A device is refused before a byte is read (/dev/zero would never end).
  StatusOr<MemgSeries> device = LoadMemgCsv("/dev/zero");
  EXPECT_EQ(device.status().code(), Status::Code::kIOError);
  EXPECT_NE(device.status().message().find("not a regular file"), std::string::npos) << device.status().message();
}

TEST(MemgData, SyntheticYearIsDeterministicPerSeedAndRealistic) {
  MemgParams p = kDefaultMemgParams;
  p.synthetic_seed = 7;
  const MemgSeries a = SyntheticYear(p), b = SyntheticYear(p);
  p.synthetic_seed = 8;
  const MemgSeries c = SyntheticYear(p);
  EXPECT_EQ(a.pv_norm, b.pv_norm);
  EXPECT_EQ(a.elec_load_kw, b.elec_load_kw);
  EXPECT_EQ(a.heat_load_kw, b.heat_load_kw);
  EXPECT_NE(a.pv_norm, c.pv_norm);
  EXPECT_NE(a.heat_load_kw, c.heat_load_kw);
  ASSERT_EQ(a.days(), 365);
  EXPECT_EQ(a.dates.front(), "2023-01-01");
  EXPECT_EQ(a.dates.back(), "2023-12-31");
  ASSERT_EQ(a.pv_norm.size(), 365u * 24);
  double summer_noon_pv = 0, winter_noon_pv = 0, summer_heat = 0, winter_heat = 0, night_elec = 0, evening_elec = 0;
  for (int d = 0; d < 365; ++d) {
    const bool winter = d < 45 || d >= 335, summer = d >= 150 && d < 240;
    EXPECT_EQ(a.pv_norm[d * 24 + 0], 0.0);  // no sun at midnight
    for (int h = 0; h < 24; ++h) {
      const size_t t = d * 24 + h;
      EXPECT_GE(a.pv_norm[t], 0.0);
      EXPECT_LE(a.pv_norm[t], 1.0);
      EXPECT_GE(a.elec_load_kw[t], 0.0);
      EXPECT_GE(a.heat_load_kw[t], 0.0);
      EXPECT_DOUBLE_EQ(a.price_sell[t], 0.5 * a.price_buy[t]);
    }
    const double noon_pv = a.pv_norm[d * 24 + 12], heat = a.heat_load_kw[d * 24 + 8];
    if (summer) summer_noon_pv += noon_pv / 90, summer_heat += heat / 90;
    if (winter) winter_noon_pv += noon_pv / 75, winter_heat += heat / 75;
    night_elec += a.elec_load_kw[d * 24 + 3] / 365;
    evening_elec += a.elec_load_kw[d * 24 + 19] / 365;
  }
  EXPECT_GT(summer_noon_pv, 1.3 * winter_noon_pv);
  EXPECT_GT(winter_heat, 2.0 * summer_heat);
  EXPECT_GT(evening_elec, 1.3 * night_elec);
  // The spec's tariff: 0.06 at 03 h, 0.10 at 08 h, 0.16 at 12 h and 19 h, 0.10 at 22 h.
  EXPECT_DOUBLE_EQ(a.price_buy[3], 0.06);
  EXPECT_DOUBLE_EQ(a.price_buy[8], 0.10);
  EXPECT_DOUBLE_EQ(a.price_buy[12], 0.16);
  EXPECT_DOUBLE_EQ(a.price_buy[19], 0.16);
  EXPECT_DOUBLE_EQ(a.price_buy[22], 0.10);
  EXPECT_DOUBLE_EQ(a.price_buy[23], 0.06);
}

TEST(MemgData, DaySplit) {
  StatusOr<DaySplit> s = MakeDaySplit(365, 231, 125);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->train.size(), 231u);
  EXPECT_EQ(s->test.size(), 125u);
  std::set<int> all(s->train.begin(), s->train.end());
  all.insert(s->test.begin(), s->test.end());
  EXPECT_EQ(all.size(), 356u);
  EXPECT_EQ(*all.rbegin(), 355);
  EXPECT_TRUE(std::is_sorted(s->test.begin(), s->test.end()));
  // Spread over the year: every quarter has test days.
  for (int q = 0; q < 4; ++q)
    EXPECT_GT(std::count_if(s->test.begin(), s->test.end(), [&](int d) { return d / 89 == q; }), 25);
  EXPECT_FALSE(MakeDaySplit(300, 231, 125).ok());
  EXPECT_FALSE(MakeDaySplit(365, 0, 125).ok());
}

TEST(MemgEnv, TrainingResetsDrawTrainingDays) {
  std::unique_ptr<MemgEnv> env = MakeMemg();
  ASSERT_NE(env, nullptr);
  const std::set<int> train(env->split().train.begin(), env->split().train.end());
  std::set<int> seen;
  Rng rng = Rng::Stream(5, "env-reset");
  double obs[kObsDim];
  for (int i = 0; i < 2000; ++i) {
    env->Reset(rng, obs);
    ASSERT_TRUE(train.count(env->day()));
    seen.insert(env->day());
    EXPECT_GE(env->battery_soc(), 0.3);
    EXPECT_LE(env->battery_soc(), 0.7);
    EXPECT_GE(env->thermal_soc(), 0.3);
    EXPECT_LE(env->thermal_soc(), 0.7);
  }
  EXPECT_GT(seen.size(), 200u);
  // Env::Reset(seed) is reproducible.
  double a[kObsDim], b[kObsDim];
  env->Reset(uint64_t{9}, a);
  const int day = env->day();
  env->Reset(uint64_t{9}, b);
  EXPECT_EQ(env->day(), day);
  EXPECT_TRUE(std::equal(a, a + kObsDim, b));
}

TEST(MemgEval, TestSplitIsReproducibleAndCarriesStorage) {
  // A fixed, obs-dependent policy.
  Policy policy = [](const float* obs, float* action) {
    action[0] = obs[4] * 2 - 1;
    action[1] = obs[4] - 0.5f;
    action[2] = obs[5] < 0.5f ? 1.0f : -1.0f;
    action[3] = obs[0];
  };
  std::unique_ptr<MemgEnv> a = MakeMemg(), b = MakeMemg();
  ASSERT_TRUE(a && b);
  const SplitTotals ra = EvaluateTestSplit(*a, policy), rb = EvaluateTestSplit(*b, policy);
  ASSERT_EQ(ra.days.size(), 125u);
  EXPECT_EQ(ra.cost_kusd, rb.cost_kusd);
  EXPECT_EQ(ra.carbon_t, rb.carbon_t);
  EXPECT_EQ(ra.unmet_heat_kwh, rb.unmet_heat_kwh);
  EXPECT_GT(ra.cost_kusd, 0);
  double sum = 0;
  for (const DayTotals& d : ra.days) sum += d.cost_usd;
  EXPECT_NEAR(ra.cost_kusd, sum / 1000, 1e-9);
  // Storage carries over: day k re-run by hand from day k-1's end state gives day k's figures.
  double obs[kObsDim], action[kActionDim];
  float obs_f[kObsDim], action_f[kActionDim];
  const DayTotals& prev = ra.days[40];
  a->ResetToDay(ra.days[41].data_day, prev.battery_soc_end, prev.thermal_soc_end, 0, obs);
  double cost = 0;
  for (int h = 0; h < 24; ++h) {
    for (int i = 0; i < kObsDim; ++i) obs_f[i] = static_cast<float>(obs[i]);
    policy(obs_f, action_f);
    for (int i = 0; i < kActionDim; ++i) action[i] = action_f[i];
    a->Step(action, obs);
    cost += a->last_step().cost_usd;
  }
  EXPECT_EQ(cost, ra.days[41].cost_usd);
  EXPECT_EQ(a->battery_soc(), ra.days[41].battery_soc_end);
  bool carried = false;  // the end states differ from the first day's start, so carrying them matters
  for (const DayTotals& d : ra.days) carried = carried || std::abs(d.thermal_soc_end - 0.5) > 0.05;
  EXPECT_TRUE(carried);

  // The rule-based dispatcher covers all heat and is reproducible too. Its hours (the dispatch chart's data)
  // balance: the supply by source equals load, charging, export and spill, each hour.
  std::vector<MemgStepInfo> hours;
  const SplitTotals rule = EvaluateTestSplit(*a, RuleBasedPolicy(*a), &hours);
  ASSERT_EQ(hours.size(), 24u * 125);
  EXPECT_EQ(hours[0].hour, 0);
  EXPECT_EQ(hours[23].hour, 23);
  EXPECT_EQ(hours[24].day, rule.days[1].data_day);
  for (const MemgStepInfo& h : hours) {
    const double supply = h.pv_kw + h.chp_kw + h.battery_discharge_kw + std::max(0.0, h.grid_kw) +
                          h.electricity_shortfall_kwh;
    const double uses = h.elec_load_kw + h.battery_charge_kw + std::max(0.0, -h.grid_kw) + h.electricity_spill_kwh;
    ASSERT_NEAR(supply, uses, 1e-6 * std::max(1.0, uses)) << "day " << h.day << " hour " << h.hour;
  }
  const SplitTotals rule2 = EvaluateTestSplit(*b, RuleBasedPolicy(*b));
  EXPECT_EQ(rule.cost_kusd, rule2.cost_kusd);
  EXPECT_LT(rule.unmet_heat_kwh, 1.0);
  EXPECT_EQ(rule.unmet_electricity_kwh, 0);

  // Writers: per-day CSV with one row a day, an SVG, and the JSON line.
  const std::string csv = TempPath("days.csv"), svg = TempPath("cost.svg");
  ASSERT_TRUE(WriteDayCsv(ra, csv).ok());
  ASSERT_TRUE(WriteCumulativeCostSvg({{"fixed", &ra}, {"rule-based", &rule}}, svg).ok());
  std::ifstream in(csv);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 126);
  std::ifstream svg_in(svg);
  std::string svg_text((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg_text.find("<polyline"), std::string::npos);
  EXPECT_NE(svg_text.find("rule-based"), std::string::npos);
  const std::string json = SplitTotalsJson(ra, "fixed", a->data().source);
  EXPECT_NE(json.find("\"cost_kusd\":"), std::string::npos);
  EXPECT_NE(json.find("\"days\":125"), std::string::npos);
  std::filesystem::remove(csv);
  std::filesystem::remove(svg);
}

// The run config's defaults (lcerl_config.proto) are the spec's table (memg_spec.h), field by field.
TEST(MemgConfig, ProtoDefaultsAreTheSpecsAndBadOptionsAreRejected) {
  const MemgParams c = config::MemgParamsFromConfig(config::MemgTaskConfig());
  const MemgParams& d = kDefaultMemgParams;
  auto same_storage = [](const StorageParams& a, const StorageParams& b) {
    return a.capacity_kwh == b.capacity_kwh && a.power_kw == b.power_kw && a.efficiency == b.efficiency &&
           a.soc_min == b.soc_min && a.soc_max == b.soc_max && a.loss_per_hour == b.loss_per_hour;
  };
  EXPECT_EQ(c.data_csv, d.data_csv);
  EXPECT_EQ(c.synthetic_seed, d.synthetic_seed);
  EXPECT_EQ(c.train_days, d.train_days);
  EXPECT_EQ(c.test_days, d.test_days);
  EXPECT_EQ(c.reset_soc_low, d.reset_soc_low);
  EXPECT_EQ(c.reset_soc_high, d.reset_soc_high);
  EXPECT_EQ(c.pv_capacity_kw, d.pv_capacity_kw);
  EXPECT_EQ(c.chp_max_kw, d.chp_max_kw);
  EXPECT_EQ(c.chp_electric_efficiency, d.chp_electric_efficiency);
  EXPECT_EQ(c.chp_thermal_efficiency, d.chp_thermal_efficiency);
  EXPECT_EQ(c.boiler_max_kw, d.boiler_max_kw);
  EXPECT_EQ(c.boiler_efficiency, d.boiler_efficiency);
  EXPECT_TRUE(same_storage(c.battery, d.battery));
  EXPECT_TRUE(same_storage(c.thermal, d.thermal));
  EXPECT_EQ(c.grid_import_max_kw, d.grid_import_max_kw);
  EXPECT_EQ(c.grid_export_max_kw, d.grid_export_max_kw);
  EXPECT_EQ(c.gas_price, d.gas_price);
  EXPECT_EQ(c.chp_om_cost, d.chp_om_cost);
  EXPECT_EQ(c.boiler_om_cost, d.boiler_om_cost);
  EXPECT_EQ(c.battery_wear_cost, d.battery_wear_cost);
  EXPECT_EQ(c.tariff_bands, d.tariff_bands);
  EXPECT_EQ(c.price_offpeak, d.price_offpeak);
  EXPECT_EQ(c.price_shoulder, d.price_shoulder);
  EXPECT_EQ(c.price_peak, d.price_peak);
  EXPECT_EQ(c.sell_price_ratio, d.sell_price_ratio);
  EXPECT_EQ(c.grid_co2_kg_per_kwh, d.grid_co2_kg_per_kwh);
  EXPECT_EQ(c.gas_co2_kg_per_kwh, d.gas_co2_kg_per_kwh);
  EXPECT_EQ(c.carbon_price_per_kg, d.carbon_price_per_kg);
  EXPECT_EQ(c.unmet_penalty_per_kwh, d.unmet_penalty_per_kwh);
  EXPECT_EQ(c.reward_scale, d.reward_scale);

  EXPECT_TRUE(config::LoadRunConfig("", {"task.name=MEMG-v0"}).ok());
  auto bad = config::LoadRunConfig("", {"task.name=MEMG-v0", "task.memg.battery_efficiency=1.5"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("battery_efficiency"), std::string::npos) << bad.status().message();
  bad = config::LoadRunConfig("", {"task.name=MEMG-v0", "task.memg.data_csv=/nonexistent/year.csv"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("/nonexistent/year.csv"), std::string::npos) << bad.status().message();
  bad = config::LoadRunConfig("", {"task.name=MEMG-v0", "task.ctrl_cost_weight=0.1"});
  EXPECT_FALSE(bad.ok());
  // The microgrid options do not disturb the MuJoCo tasks.
  EXPECT_TRUE(config::LoadRunConfig("", {"task.name=Hopper-v4", "task.memg.train_days=10"}).ok());
}

}  // namespace
}  // namespace lcerl::env::memg
