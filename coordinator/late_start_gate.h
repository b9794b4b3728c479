// LateStartGate: whether the EA part of Algorithm 1 (line 10) runs after an RL episode, as a function of the
// counted steps j. Open iff j >= T_EA = delta * T_ep (paper eq. 1) when late start is on, from j = 0 when it is off,
// and closed again from the early-stop step on (ablation, paper Fig. 6). A plain value; thread-safe (immutable).
#pragma once

#include <cstdint>

#include "common/config/lcerl_config.pb.h"

namespace lcerl::coordinator {

struct LateStartGateOptions {
  bool late_start = true;            // false: EA from the first episode (ablation)
  double delta = 0.2;                // late-start fraction of the counted budget
  double early_stop_fraction = 0.0;  // EA off again at this fraction of the budget; 0 = never
  int64_t counted_budget = 0;        // T_ep, counted steps
};

class LateStartGate {
 public:
  explicit LateStartGate(const LateStartGateOptions& options);
  // From lcerl.late_start, lcerl.delta, lcerl.early_stop_fraction and budget.counted_steps.
  static LateStartGate FromConfig(const config::RunConfig& config);

  bool IsOpen(int64_t counted_steps) const {
    return counted_steps >= late_start_step_ && (early_stop_step_ < 0 || counted_steps < early_stop_step_);
  }
  // The smallest j at which the gate is open (0 without late start).
  int64_t late_start_step() const { return late_start_step_; }
  // The smallest j at which the gate is closed again; -1 if never.
  int64_t early_stop_step() const { return early_stop_step_; }

 private:
  int64_t late_start_step_;
  int64_t early_stop_step_;
};

}  // namespace lcerl::coordinator
