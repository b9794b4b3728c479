// The test-split evaluation of MEMG-v0 (spec "Episode"; the paper's Table VI and Fig. 12): a deterministic policy
// runs the test days in calendar order with the storage state carried from each day to the next, and the totals
// are summed: cost (k$), carbon (t), unmet electricity and heat (kWh). Writers for the per-day CSV, the cumulative
// cost SVG and the JSON line of `lcerl eval --split test`. Thread safety: as the env and policy passed in.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/env/memg/memg_env.h"
#include "common/util/status.h"

namespace lcerl::env::memg {

// Same signature as episode::Policy: obs has kObsDim floats, action gets kActionDim floats.
using Policy = std::function<void(const float* obs, float* action)>;

struct DayTotals {
  int data_day = 0;  // index into the data's days
  std::string date;
  double cost_usd = 0, carbon_kg = 0, unmet_electricity_kwh = 0, unmet_heat_kwh = 0;
  double episode_return = 0;  // the reward summed over the day
  double battery_soc_end = 0, thermal_soc_end = 0;
};

struct SplitTotals {
  std::vector<DayTotals> days;  // in the order run
  double cost_kusd = 0;         // thousand $
  double carbon_t = 0;          // tonnes CO2
  double unmet_electricity_kwh = 0, unmet_heat_kwh = 0;
  double return_sum = 0;
};

// Runs `days` in order. The first day starts with both SOCs at the middle of the reset range
// ((reset_soc_low + reset_soc_high) / 2) and no previous CHP output; each later day starts where the last ended.
// With hours set, every hour's outcome is appended to it, in the order run (24 per day).
SplitTotals EvaluateDays(MemgEnv& env, const std::vector<int>& days, const Policy& policy,
                         std::vector<MemgStepInfo>* hours = nullptr);
// EvaluateDays over env.split().test.
SplitTotals EvaluateTestSplit(MemgEnv& env, const Policy& policy, std::vector<MemgStepInfo>* hours = nullptr);

// One row per day: order, data_day, date, cost_usd, carbon_kg, unmet_electricity_kwh, unmet_heat_kwh, return,
// cumulative_cost_kusd, battery_soc_end, thermal_soc_end (numbers in shortest round-trip form).
Status WriteDayCsv(const SplitTotals& totals, const std::string& path);
// Cumulative cost (k$) over the test days, one line per (label, totals), drawn by hand (paper Fig. 12's form).
Status WriteCumulativeCostSvg(const std::vector<std::pair<std::string, const SplitTotals*>>& series,
                              const std::string& path);
// {"task":"MEMG-v0","split":"test","policy":...,"days":125,"cost_kusd":...,"carbon_t":...,
//  "unmet_electricity_kwh":...,"unmet_heat_kwh":...,"unmet_energy_kwh":...,"return":...,"data":...} (no newline).
std::string SplitTotalsJson(const SplitTotals& totals, const std::string& policy, const std::string& data_source);

}  // namespace lcerl::env::memg
