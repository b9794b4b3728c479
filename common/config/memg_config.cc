#include "common/config/memg_config.h"

#include "common/env/registry.h"

namespace lcerl::config {

env::memg::MemgParams MemgParamsFromConfig(const MemgTaskConfig& m) {
  env::memg::MemgParams p;
  p.data_csv = m.data_csv();
  p.synthetic_seed = m.synthetic_seed();
  p.train_days = m.train_days();
  p.test_days = m.test_days();
  p.reset_soc_low = m.reset_soc_low();
  p.reset_soc_high = m.reset_soc_high();
  p.pv_capacity_kw = m.pv_capacity_kw();
  p.chp_max_kw = m.chp_max_kw();
  p.chp_electric_efficiency = m.chp_electric_efficiency();
  p.chp_thermal_efficiency = m.chp_thermal_efficiency();
  p.boiler_max_kw = m.boiler_max_kw();
  p.boiler_efficiency = m.boiler_efficiency();
  p.battery = {m.battery_capacity_kwh(), m.battery_power_kw(), m.battery_efficiency(),
               m.battery_soc_min(),      m.battery_soc_max(),  m.battery_loss_per_hour()};
  p.thermal = {m.thermal_capacity_kwh(), m.thermal_power_kw(), m.thermal_efficiency(),
               m.thermal_soc_min(),      m.thermal_soc_max(),  m.thermal_loss_per_hour()};
  p.grid_import_max_kw = m.grid_import_max_kw();
  p.grid_export_max_kw = m.grid_export_max_kw();
  p.gas_price = m.gas_price();
  p.chp_om_cost = m.chp_om_cost();
  p.boiler_om_cost = m.boiler_om_cost();
  p.battery_wear_cost = m.battery_wear_cost();
  p.tariff_bands = m.tariff_bands();
  p.price_offpeak = m.price_offpeak();
  p.price_shoulder = m.price_shoulder();
  p.price_peak = m.price_peak();
  p.sell_price_ratio = m.sell_price_ratio();
  p.grid_co2_kg_per_kwh = m.grid_co2_kg_per_kwh();
  p.gas_co2_kg_per_kwh = m.gas_co2_kg_per_kwh();
  p.carbon_price_per_kg = m.carbon_price_per_kg();
  p.unmet_penalty_per_kwh = m.unmet_penalty_per_kwh();
  p.reward_scale = m.reward_scale();
  return p;
}

Status ValidateMemgTaskConfig(const TaskConfig& t) {
  if (t.has_terminate_when_unhealthy() || t.has_exclude_current_positions_from_observation() ||
      t.has_reset_noise_scale() || t.has_ctrl_cost_weight() || t.has_forward_reward_weight() ||
      t.has_healthy_reward() || t.has_use_contact_forces() || t.has_contact_cost_weight())
    return Status::InvalidArgument("MEMG-v0 takes only the microgrid options task.memg.*, not the MuJoCo ones");
  env::TaskOptions options;
  options.memg = MemgParamsFromConfig(t.memg());
  // Makes the data too, so that a missing or malformed CSV is reported before a run starts.
  StatusOr<env::TaskSpec> spec = env::DescribeTask(env::memg::kMemgTaskName, options);
  return spec.ok() ? Status::OK() : spec.status();
}

}  // namespace lcerl::config
