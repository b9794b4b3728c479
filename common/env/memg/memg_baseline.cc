#include "common/env/memg/memg_baseline.h"

#include <algorithm>

namespace lcerl::env::memg {
namespace {

// The action that asks for `value` on a device whose range [low, high] maps linearly onto [-1, 1].
double ToAction(double value, double low, double high) {
  if (high <= low) return -1.0;
  return std::clamp(2.0 * (value - low) / (high - low) - 1.0, -1.0, 1.0);
}

}  // namespace

void RuleBasedAction(const MemgEnv& env, double* action) {
  const MemgParams& p = env.params();
  const int h = env.elapsed_steps();
  double cheapest = env.price_buy(0), dearest = env.price_buy(0);
  for (int k = 1; k < kHoursPerDay; ++k) {
    cheapest = std::min(cheapest, env.price_buy(k));
    dearest = std::max(dearest, env.price_buy(k));
  }
  const double price = env.price_buy(h);
  const bool cheap = dearest > cheapest && price <= cheapest;
  const bool peak = dearest > cheapest && price >= dearest;
  const double heat_load = env.heat_load_kw(h);
  const double net_elec = env.elec_load_kw(h) - env.pv_available_kw(h);
  const double heat_per_elec = p.chp_thermal_efficiency / p.chp_electric_efficiency;

  // CHP: heat-led (its heat displaces boiler gas, so it is cheaper and cleaner than grid power), never exporting;
  // at the peak price, electricity-led.
  double chp = std::min(heat_load / heat_per_elec, net_elec);
  if (peak) chp = net_elec;
  chp = std::clamp(chp, 0.0, p.chp_max_kw);
  const double chp_heat = chp * heat_per_elec;

  // Thermal store: absorb CHP heat beyond the load, give heat back when the CHP falls short.
  const double thermal = ProjectStoragePower(p.thermal, env.thermal_soc(),
                                             std::clamp(chp_heat - heat_load, -p.thermal.power_kw, p.thermal.power_kw));
  const double boiler = std::clamp(heat_load - chp_heat + thermal, 0.0, p.boiler_max_kw);

  // Battery: charge when power is cheapest or PV is left over, discharge (without exporting) at the peak.
  const double residual = net_elec - chp;
  double battery = 0.0;
  if (cheap)
    battery = p.battery.power_kw;
  else if (residual < 0)
    battery = -residual;
  else if (peak)
    battery = -residual;
  battery =
      ProjectStoragePower(p.battery, env.battery_soc(), std::clamp(battery, -p.battery.power_kw, p.battery.power_kw));

  action[0] = ToAction(chp, 0.0, p.chp_max_kw);
  action[1] = ToAction(boiler, 0.0, p.boiler_max_kw);
  action[2] = ToAction(battery, -p.battery.power_kw, p.battery.power_kw);
  action[3] = ToAction(thermal, -p.thermal.power_kw, p.thermal.power_kw);
}

Policy RuleBasedPolicy(const MemgEnv& env) {
  return [&env](const float*, float* action) {
    double a[kActionDim];
    RuleBasedAction(env, a);
    for (int i = 0; i < kActionDim; ++i) action[i] = static_cast<float>(a[i]);
  };
}

}  // namespace lcerl::env::memg
