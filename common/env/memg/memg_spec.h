// MEMG-v0: the multi-energy microgrid scheduling task's parameters (../shared/design/memg-spec.md), as data.
// kDefaultMemgParams is the spec's table; every field is also a run-config option (task.memg, lcerl_config.proto)
// with the same default. Units: kW, kWh, $, kg CO2; one step is one hour. Plain data: safe to share read-only.
#pragma once

#include <cstdint>
#include <string>

#include "common/util/status.h"

namespace lcerl::env::memg {

inline constexpr const char* kMemgTaskName = "MEMG-v0";
inline constexpr int kHoursPerDay = 24;  // spec: step 1 h, one episode = one calendar day
// Observation: hour sin, hour cos, PV available, electric load, heat load, buy price, sell price, grid CO2,
// battery SOC, thermal SOC, previous CHP output (spec "State").
inline constexpr int kObsDim = 11;
// Action: CHP power, boiler heat, battery power (+ charge), thermal-store power (+ charge), each in [-1, 1].
inline constexpr int kActionDim = 4;

// One store (battery or thermal): SOC(t+1) = SOC(t)(1 - loss) + (eta P_ch - P_dis / eta) dt / E.
struct StorageParams {
  double capacity_kwh;
  double power_kw;    // charge and discharge limit
  double efficiency;  // eta, each way
  double soc_min;
  double soc_max;
  double loss_per_hour;  // self-discharge fraction per hour
};

struct MemgParams {
  // Data and split.
  std::string data_csv;  // empty = the synthetic year (memg_data.h)
  uint64_t synthetic_seed = 0;
  int train_days = 231;  // paper Section IV.F
  int test_days = 125;
  // Training resets: both SOCs ~ U[reset_soc_low, reset_soc_high].
  double reset_soc_low = 0.3;
  double reset_soc_high = 0.7;
  // Devices.
  double pv_capacity_kw = 2000;
  double chp_max_kw = 2000;  // electric output; heat H = P * thermal / electric efficiency
  double chp_electric_efficiency = 0.35;
  double chp_thermal_efficiency = 0.45;
  double boiler_max_kw = 3000;  // heat output
  double boiler_efficiency = 0.90;
  StorageParams battery = {2000, 500, 0.95, 0.1, 0.9, 0.001};
  StorageParams thermal = {2000, 500, 0.90, 0.1, 0.9, 0.01};
  double grid_import_max_kw = 5000;
  double grid_export_max_kw = 5000;
  // Prices ($/kWh).
  double gas_price = 0.03;
  double chp_om_cost = 0.01;         // per kWh electric
  double boiler_om_cost = 0.005;     // per kWh heat
  double battery_wear_cost = 0.005;  // per kWh throughput
  // The synthetic year's tariff (a CSV brings its own prices): band of each hour, O/S/P.
  std::string tariff_bands = "OOOOOOOSSSPPPPPSSSPPPSSO";  // off-peak 23-07, peak 10-15 and 18-21
  double price_offpeak = 0.06;
  double price_shoulder = 0.10;
  double price_peak = 0.16;
  double sell_price_ratio = 0.5;  // sell = half of buy
  // Carbon (kg/kWh).
  double grid_co2_kg_per_kwh = 0.6;  // when the data has no grid_co2 column
  double gas_co2_kg_per_kwh = 0.202;
  // Reward r = -(cost + carbon_price * CO2 + unmet_penalty * unmet) / reward_scale.
  double carbon_price_per_kg = 0.03;
  double unmet_penalty_per_kwh = 1.0;
  double reward_scale = 1000;
};

inline const MemgParams kDefaultMemgParams{};

// InvalidArgument naming the first bad field (e.g. "battery_soc_min must be < battery_soc_max").
Status ValidateMemgParams(const MemgParams& p);

}  // namespace lcerl::env::memg
