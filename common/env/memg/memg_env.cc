#include "common/env/memg/memg_env.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lcerl::env::memg {
namespace {

// Actions are device set-points: values outside [-1, 1] (or NaN) are held at the device limits (0 for NaN), a
// physical limit rather than a penalty.
double ClampAction(double a) { return std::isnan(a) ? 0.0 : std::clamp(a, -1.0, 1.0); }

double MaxOf(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, x);
  return m;
}

}  // namespace

MemgRewardTerms RewardTermsOf(const MemgParams& p, const MemgStepInfo& hour) {
  const double carbon_usd = p.carbon_price_per_kg * hour.carbon_kg;
  const double unmet_usd = p.unmet_penalty_per_kwh * (hour.unmet_electricity_kwh() + hour.unmet_heat_kwh);
  MemgRewardTerms t;
  t.cost = hour.cost_usd / p.reward_scale;
  t.carbon = carbon_usd / p.reward_scale;
  t.unmet = unmet_usd / p.reward_scale;
  t.reward = -(hour.cost_usd + carbon_usd + unmet_usd) / p.reward_scale;
  return t;
}

double ProjectStoragePower(const StorageParams& s, double soc, double requested_kw) {
  const double kept = soc * (1.0 - s.loss_per_hour);
  // Energy (kWh) that may enter (+) the store this hour without crossing each bound, as terminal power: charging
  // stores eta * P, discharging removes P / eta (spec "Dynamics").
  auto power_for = [&](double energy_kwh) {
    return energy_kwh >= 0 ? energy_kwh / s.efficiency : energy_kwh * s.efficiency;
  };
  const double lo = std::max(-s.power_kw, power_for((s.soc_min - kept) * s.capacity_kwh));
  const double hi = std::min(s.power_kw, power_for((s.soc_max - kept) * s.capacity_kwh));
  return std::min(std::max(requested_kw, lo), std::max(lo, hi));
}

double NextSoc(const StorageParams& s, double soc, double power_kw) {
  const double stored = power_kw >= 0 ? s.efficiency * power_kw : power_kw / s.efficiency;
  return std::clamp(soc * (1.0 - s.loss_per_hour) + stored / s.capacity_kwh, s.soc_min, s.soc_max);
}

StatusOr<std::unique_ptr<MemgEnv>> MemgEnv::Make(const MemgParams& p) {
  if (Status s = ValidateMemgParams(p); !s.ok()) return s;
  StatusOr<std::shared_ptr<const MemgSeries>> data = LoadMemgData(p);
  if (!data.ok()) return data.status();
  StatusOr<DaySplit> split = MakeDaySplit((*data)->days(), p.train_days, p.test_days);
  if (!split.ok()) return Status::InvalidArgument("MEMG-v0 (" + (*data)->source + "): " + split.status().message());
  return std::make_unique<MemgEnv>(p, std::move(*data), std::move(*split));
}

MemgEnv::MemgEnv(const MemgParams& p, std::shared_ptr<const MemgSeries> data, DaySplit split)
    : params_(p), data_(std::move(data)), split_(std::move(split)) {
  spec_.name = kMemgTaskName;
  spec_.obs_dim = kObsDim;
  spec_.action_dim = kActionDim;
  spec_.action_low.assign(kActionDim, -1.0);
  spec_.action_high.assign(kActionDim, 1.0);
  spec_.max_episode_steps = kHoursPerDay;
  spec_.frame_skip = 1;
  spec_.dt = 3600.0;
  elec_scale_ = std::max(1.0, MaxOf(data_->elec_load_kw));
  heat_scale_ = std::max(1.0, MaxOf(data_->heat_load_kw));
  price_scale_ = std::max(1e-9, MaxOf(data_->price_buy));
  co2_scale_ =
      data_->grid_co2.empty() ? std::max(1e-9, params_.grid_co2_kg_per_kwh) : std::max(1e-9, MaxOf(data_->grid_co2));
}

size_t MemgEnv::Index(int hour) const {
  return (static_cast<size_t>(day_) * kHoursPerDay + hour) % data_->pv_norm.size();
}
double MemgEnv::pv_available_kw(int hour) const { return data_->pv_norm[Index(hour)] * params_.pv_capacity_kw; }
double MemgEnv::elec_load_kw(int hour) const { return data_->elec_load_kw[Index(hour)]; }
double MemgEnv::heat_load_kw(int hour) const { return data_->heat_load_kw[Index(hour)]; }
double MemgEnv::price_buy(int hour) const { return data_->price_buy[Index(hour)]; }
double MemgEnv::price_sell(int hour) const { return data_->price_sell[Index(hour)]; }
double MemgEnv::grid_co2(int hour) const {
  return data_->grid_co2.empty() ? params_.grid_co2_kg_per_kwh : data_->grid_co2[Index(hour)];
}

void MemgEnv::Reset(Rng& rng, double* obs) {
  const int day = split_.train[rng.Below(split_.train.size())];
  const double battery = rng.Uniform(params_.reset_soc_low, params_.reset_soc_high);
  const double thermal = rng.Uniform(params_.reset_soc_low, params_.reset_soc_high);
  ResetToDay(day, battery, thermal, 0.0, obs);
}

void MemgEnv::ResetToDay(int day, double battery_soc, double thermal_soc, double previous_chp_kw, double* obs) {
  day_ = day;
  hour_ = 0;
  battery_soc_ = std::clamp(battery_soc, params_.battery.soc_min, params_.battery.soc_max);
  thermal_soc_ = std::clamp(thermal_soc, params_.thermal.soc_min, params_.thermal.soc_max);
  previous_chp_kw_ = previous_chp_kw;
  last_ = MemgStepInfo{};
  WriteObservation(obs);
}

void MemgEnv::WriteObservation(double* obs) const {
  const double phase = 2.0 * std::numbers::pi * (hour_ % kHoursPerDay) / kHoursPerDay;
  obs[0] = std::sin(phase);
  obs[1] = std::cos(phase);
  obs[2] = data_->pv_norm[Index(hour_)];
  obs[3] = elec_load_kw(hour_) / elec_scale_;
  obs[4] = heat_load_kw(hour_) / heat_scale_;
  obs[5] = price_buy(hour_) / price_scale_;
  obs[6] = price_sell(hour_) / price_scale_;
  obs[7] = grid_co2(hour_) / co2_scale_;
  obs[8] = battery_soc_;
  obs[9] = thermal_soc_;
  obs[10] = params_.chp_max_kw > 0 ? previous_chp_kw_ / params_.chp_max_kw : 0.0;
}

StepResult MemgEnv::Step(const double* action, double* obs) {
  const MemgParams& p = params_;
  MemgStepInfo& s = last_;
  s = MemgStepInfo{};
  s.day = day_;
  s.hour = hour_;
  s.pv_kw = pv_available_kw(hour_);
  s.elec_load_kw = elec_load_kw(hour_);
  s.heat_load_kw = heat_load_kw(hour_);

  // Action mapping (spec "Action"): CHP and boiler from [-1, 1] onto [0, max]; storage onto [-power, +power].
  s.chp_kw = 0.5 * (ClampAction(action[0]) + 1.0) * p.chp_max_kw;
  s.chp_heat_kw = s.chp_kw * p.chp_thermal_efficiency / p.chp_electric_efficiency;
  s.boiler_heat_kw = 0.5 * (ClampAction(action[1]) + 1.0) * p.boiler_max_kw;
  const double battery_kw = ProjectStoragePower(p.battery, battery_soc_, ClampAction(action[2]) * p.battery.power_kw);
  // The thermal store can only be charged with heat that is produced this hour (nothing else supplies heat).
  double thermal_request = ClampAction(action[3]) * p.thermal.power_kw;
  thermal_request = std::min(thermal_request, s.chp_heat_kw + s.boiler_heat_kw);
  const double thermal_kw = ProjectStoragePower(p.thermal, thermal_soc_, thermal_request);
  s.battery_charge_kw = std::max(battery_kw, 0.0);
  s.battery_discharge_kw = std::max(-battery_kw, 0.0);
  s.thermal_charge_kw = std::max(thermal_kw, 0.0);
  s.thermal_discharge_kw = std::max(-thermal_kw, 0.0);

  // The grid closes the electric balance within its limits; what the limits cut is unmet (spec "Grid").
  const double grid_needed = s.elec_load_kw + s.battery_charge_kw - s.battery_discharge_kw - s.pv_kw - s.chp_kw;
  s.grid_kw = std::clamp(grid_needed, -p.grid_export_max_kw, p.grid_import_max_kw);
  s.electricity_shortfall_kwh = std::max(grid_needed - p.grid_import_max_kw, 0.0);
  s.electricity_spill_kwh = std::max(-p.grid_export_max_kw - grid_needed, 0.0);

  const double heat_supplied = s.chp_heat_kw + s.boiler_heat_kw + s.thermal_discharge_kw - s.thermal_charge_kw;
  s.unmet_heat_kwh = std::max(s.heat_load_kw - heat_supplied, 0.0);
  s.dumped_heat_kwh = std::max(heat_supplied - s.heat_load_kw, 0.0);

  s.gas_kwh = s.chp_kw / p.chp_electric_efficiency + s.boiler_heat_kw / p.boiler_efficiency;
  const double import_kwh = std::max(s.grid_kw, 0.0), export_kwh = std::max(-s.grid_kw, 0.0);
  s.cost_usd = price_buy(hour_) * import_kwh - price_sell(hour_) * export_kwh + p.gas_price * s.gas_kwh +
               p.chp_om_cost * s.chp_kw + p.boiler_om_cost * s.boiler_heat_kw +
               p.battery_wear_cost * (s.battery_charge_kw + s.battery_discharge_kw);
  s.carbon_kg = grid_co2(hour_) * import_kwh + p.gas_co2_kg_per_kwh * s.gas_kwh;

  battery_soc_ = NextSoc(p.battery, battery_soc_, battery_kw);
  thermal_soc_ = NextSoc(p.thermal, thermal_soc_, thermal_kw);
  s.battery_soc = battery_soc_;
  s.thermal_soc = thermal_soc_;
  previous_chp_kw_ = s.chp_kw;

  StepResult result;
  result.reward = RewardTermsOf(p, s).reward;
  ++hour_;
  result.truncated = hour_ >= kHoursPerDay;  // one episode is one day; storage state is not terminal
  WriteObservation(obs);
  return result;
}

}  // namespace lcerl::env::memg
