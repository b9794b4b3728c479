// MemgEnv: MEMG-v0, hourly scheduling of a multi-energy microgrid (CHP, gas boiler, battery, thermal store, PV,
// grid) over one calendar day per episode (../shared/design/memg-spec.md, docs/memg.md). Actions in [-1, 1]^4 map
// linearly onto CHP power, boiler heat, battery and thermal-store power (+ charge); storage power is projected onto
// what the SOC bounds allow, the grid is the slack of the electric balance (clipped to its limits; clipped energy
// is unmet), surplus heat is dumped and missing heat is unmet. Each step's physical outcome, cost and carbon are
// in last_step() (Env's StepResult carries only the reward). The data is shared read-only between instances.
// Thread safety: as Env.
#pragma once

#include <memory>
#include <span>

#include "common/env/env.h"
#include "common/env/memg/memg_data.h"
#include "common/env/memg/memg_spec.h"

namespace lcerl::env::memg {

// One hour's outcome, after projection and clipping. Power values equal the hour's energy in kWh (dt = 1 h).
// Electric balance: pv + chp + battery_discharge + grid + electricity_shortfall
//                   = elec_load + battery_charge + electricity_spill.
// Heat balance: chp_heat + boiler_heat + thermal_discharge + unmet_heat = heat_load + thermal_charge + dumped_heat.
struct MemgStepInfo {
  int day = 0;   // index into the data's days
  int hour = 0;  // 0..23, the hour scheduled
  double pv_kw = 0, elec_load_kw = 0, heat_load_kw = 0;
  double chp_kw = 0, chp_heat_kw = 0, boiler_heat_kw = 0;
  double battery_charge_kw = 0, battery_discharge_kw = 0;  // at the store's terminals
  double thermal_charge_kw = 0, thermal_discharge_kw = 0;
  double grid_kw = 0;                    // + import, - export, within the limits
  double electricity_shortfall_kwh = 0;  // demand the import limit left unserved
  double electricity_spill_kwh = 0;      // surplus the export limit could not take
  double unmet_heat_kwh = 0;
  double dumped_heat_kwh = 0;
  double gas_kwh = 0;                       // G = P_chp / eta_e + H_gb / eta_gb
  double cost_usd = 0;                      // spec C_t
  double carbon_kg = 0;                     // spec E_t
  double battery_soc = 0, thermal_soc = 0;  // after the hour

  double unmet_electricity_kwh() const { return electricity_shortfall_kwh + electricity_spill_kwh; }
};

// The hour's reward and its three terms, each in the reward's units and positive as a cost: the energy cost, the
// carbon at carbon_price_per_kg and the unmet energy at unmet_penalty_per_kwh, all over reward_scale. reward is
// -(cost + carbon + unmet), summed before the one division by reward_scale (so it rounds as the spec's formula).
struct MemgRewardTerms {
  double cost = 0, carbon = 0, unmet = 0;
  double reward = 0;
};
MemgRewardTerms RewardTermsOf(const MemgParams& p, const MemgStepInfo& hour);

// The charge (+) / discharge (-) power nearest to requested_kw that the store can take this hour: within
// +-power_kw and keeping SOC in [soc_min, soc_max] after the hour's loss. If the loss alone would take SOC below
// soc_min the result is the small charge that holds it there. (ValidateMemgParams ensures power_kw can do that.)
double ProjectStoragePower(const StorageParams& s, double soc, double requested_kw);
// SOC after an hour at power_kw: SOC(1 - loss) + (eta P_ch - P_dis / eta) / E, clamped to the bounds (rounding).
double NextSoc(const StorageParams& s, double soc, double power_kw);

class MemgEnv final : public Env {
 public:
  // Validates p, loads the data (CSV or synthetic year) and makes the split. Errors name the option or file.
  static StatusOr<std::unique_ptr<MemgEnv>> Make(const MemgParams& p);
  MemgEnv(const MemgParams& p, std::shared_ptr<const MemgSeries> data, DaySplit split);

  using Env::Reset;
  const TaskSpec& spec() const override { return spec_; }
  // A training episode: a day drawn uniformly from split().train, both SOCs ~ U[reset_soc_low, reset_soc_high],
  // previous CHP output 0.
  void Reset(Rng& rng, double* obs) override;
  StepResult Step(const double* action, double* obs) override;
  int elapsed_steps() const override { return hour_; }
  std::span<const double> qpos() const override { return {}; }
  std::span<const double> qvel() const override { return {}; }

  // Starts the given data day from a given storage state (the test split carries storage across days).
  void ResetToDay(int day, double battery_soc, double thermal_soc, double previous_chp_kw, double* obs);

  const MemgStepInfo& last_step() const { return last_; }
  const MemgParams& params() const { return params_; }
  const MemgSeries& data() const { return *data_; }
  const DaySplit& split() const { return split_; }
  int day() const { return day_; }
  double battery_soc() const { return battery_soc_; }
  double thermal_soc() const { return thermal_soc_; }
  double previous_chp_kw() const { return previous_chp_kw_; }
  // The data of hour `hour` of the current day (hour may be 24: the next day's first hour, wrapping at the end).
  double pv_available_kw(int hour) const;
  double elec_load_kw(int hour) const;
  double heat_load_kw(int hour) const;
  double price_buy(int hour) const;
  double price_sell(int hour) const;
  double grid_co2(int hour) const;

 private:
  size_t Index(int hour) const;
  void WriteObservation(double* obs) const;

  MemgParams params_;
  std::shared_ptr<const MemgSeries> data_;
  DaySplit split_;
  TaskSpec spec_;
  // Observation scales: the data's maxima, so that the observation is about [0, 1] for any data.
  double elec_scale_ = 1, heat_scale_ = 1, price_scale_ = 1, co2_scale_ = 1;
  int day_ = 0;
  int hour_ = 0;
  double battery_soc_ = 0.5, thermal_soc_ = 0.5, previous_chp_kw_ = 0;
  MemgStepInfo last_;
};

}  // namespace lcerl::env::memg
