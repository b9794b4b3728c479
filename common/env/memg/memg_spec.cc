#include "common/env/memg/memg_spec.h"

#include <cmath>

namespace lcerl::env::memg {
namespace {

class Check {
 public:
  void Require(bool ok, const std::string& what) {
    if (!ok && first_.empty()) first_ = what;
  }
  void NonNegative(double v, const char* name) {
    Require(v >= 0 && std::isfinite(v), std::string(name) + " must be >= 0");
  }
  void Positive(double v, const char* name) { Require(v > 0 && std::isfinite(v), std::string(name) + " must be > 0"); }
  void Fraction(double v, const char* name) { Require(v > 0 && v <= 1, std::string(name) + " must be in (0, 1]"); }
  void Storage(const StorageParams& s, const std::string& name) {
    Positive(s.capacity_kwh, (name + "_capacity_kwh").c_str());
    Positive(s.power_kw, (name + "_power_kw").c_str());
    Fraction(s.efficiency, (name + "_efficiency").c_str());
    Require(s.soc_min >= 0 && s.soc_min < s.soc_max && s.soc_max <= 1,
            name + "_soc_min and _soc_max must satisfy 0 <= min < max <= 1");
    Require(s.loss_per_hour >= 0 && s.loss_per_hour < 1, name + "_loss_per_hour must be in [0, 1)");
    // The projection holds SOC at soc_min by charging what the hour's loss takes; the power limit must allow it.
    Require(s.power_kw * s.efficiency >= s.loss_per_hour * s.soc_max * s.capacity_kwh,
            name + "_power_kw is too small to make up the self-discharge");
  }
  Status status() const { return first_.empty() ? Status::OK() : Status::InvalidArgument("MEMG-v0: " + first_); }

 private:
  std::string first_;
};

}  // namespace

Status ValidateMemgParams(const MemgParams& p) {
  Check c;
  c.Positive(p.train_days, "train_days");
  c.Positive(p.test_days, "test_days");
  c.NonNegative(p.pv_capacity_kw, "pv_capacity_kw");
  c.NonNegative(p.chp_max_kw, "chp_max_kw");
  c.Fraction(p.chp_electric_efficiency, "chp_electric_efficiency");
  c.Fraction(p.chp_thermal_efficiency, "chp_thermal_efficiency");
  c.Require(p.chp_electric_efficiency + p.chp_thermal_efficiency <= 1,
            "chp_electric_efficiency + chp_thermal_efficiency must be <= 1");
  c.NonNegative(p.boiler_max_kw, "boiler_max_kw");
  c.Fraction(p.boiler_efficiency, "boiler_efficiency");
  c.Storage(p.battery, "battery");
  c.Storage(p.thermal, "thermal");
  c.Require(p.reset_soc_low <= p.reset_soc_high, "reset_soc_low must be <= reset_soc_high");
  c.Require(p.reset_soc_low >= p.battery.soc_min && p.reset_soc_high <= p.battery.soc_max &&
                p.reset_soc_low >= p.thermal.soc_min && p.reset_soc_high <= p.thermal.soc_max,
            "[reset_soc_low, reset_soc_high] must lie within both stores' SOC bounds");
  c.NonNegative(p.grid_import_max_kw, "grid_import_max_kw");
  c.NonNegative(p.grid_export_max_kw, "grid_export_max_kw");
  c.NonNegative(p.gas_price, "gas_price");
  c.NonNegative(p.chp_om_cost, "chp_om_cost");
  c.NonNegative(p.boiler_om_cost, "boiler_om_cost");
  c.NonNegative(p.battery_wear_cost, "battery_wear_cost");
  bool bands_ok = p.tariff_bands.size() == static_cast<size_t>(kHoursPerDay);
  for (char b : p.tariff_bands) bands_ok = bands_ok && (b == 'O' || b == 'S' || b == 'P');
  c.Require(bands_ok,
            "tariff_bands must be 24 letters O (off-peak), S (shoulder) or P (peak), got '" + p.tariff_bands + "'");
  c.NonNegative(p.price_offpeak, "price_offpeak");
  c.NonNegative(p.price_shoulder, "price_shoulder");
  c.NonNegative(p.price_peak, "price_peak");
  c.NonNegative(p.sell_price_ratio, "sell_price_ratio");
  c.NonNegative(p.grid_co2_kg_per_kwh, "grid_co2_kg_per_kwh");
  c.NonNegative(p.gas_co2_kg_per_kwh, "gas_co2_kg_per_kwh");
  c.NonNegative(p.carbon_price_per_kg, "carbon_price_per_kg");
  c.NonNegative(p.unmet_penalty_per_kwh, "unmet_penalty_per_kwh");
  c.Positive(p.reward_scale, "reward_scale");
  return c.status();
}

}  // namespace lcerl::env::memg
