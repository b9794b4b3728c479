#include "coordinator/late_start_gate.h"

#include <cmath>

namespace lcerl::coordinator {
namespace {

// The first integer j with j >= fraction * budget. The product is rounded away from representation error first
// (0.2 * 300000 must give 60000, not 60001).
int64_t FirstStepAtOrAbove(double fraction, int64_t budget) {
  const double exact = fraction * static_cast<double>(budget);
  const double nearest = std::nearbyint(exact);
  if (std::fabs(exact - nearest) <= 1e-9 * std::max(1.0, std::fabs(exact))) return static_cast<int64_t>(nearest);
  return static_cast<int64_t>(std::ceil(exact));
}

}  // namespace

LateStartGate::LateStartGate(const LateStartGateOptions& options)
    : late_start_step_(options.late_start ? FirstStepAtOrAbove(options.delta, options.counted_budget) : 0),
      early_stop_step_(options.early_stop_fraction > 0
                           ? FirstStepAtOrAbove(options.early_stop_fraction, options.counted_budget)
                           : -1) {}

LateStartGate LateStartGate::FromConfig(const config::RunConfig& config) {
  LateStartGateOptions options;
  options.late_start = config.lcerl().late_start();
  options.delta = config.lcerl().delta();
  options.early_stop_fraction = config.lcerl().early_stop_fraction();
  options.counted_budget = config.budget().counted_steps();
  return LateStartGate(options);
}

}  // namespace lcerl::coordinator
