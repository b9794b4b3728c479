// StepAccounting: the step counter j of Algorithm 1 and the total env steps, in either counting mode (spec
// "Counting steps"). PAPER_LITERAL counts only RL and elite steps (Alg. 1 lines 8, 32); EVERY_STEP (CEM-RL,
// ERL-Re2) also counts the fitness episodes (f_before, mutation candidates, SGD children). Learning-curve
// evaluations are measurements: never recorded here, in either mode. Not thread-safe.
#pragma once

#include <cstdint>

#include "common/config/lcerl_config.pb.h"

namespace lcerl::coordinator {

enum class EpisodeKind {
  kRl,       // the RL actor's own episode (lines 4-9)
  kElite,    // an elite's episode (lines 27-34)
  kFitness,  // f_before, DOPM/proximal candidates, SGD children (lines 18 and the DOPM rounds)
};

class StepAccounting {
 public:
  explicit StepAccounting(config::StepCounting mode) : mode_(mode) {}

  // Whether steps of this kind advance j in this mode.
  bool Counts(EpisodeKind kind) const { return kind != EpisodeKind::kFitness || mode_ == config::EVERY_STEP; }
  // Records env steps taken (steps >= 0).
  void Record(EpisodeKind kind, int64_t steps) {
    total_env_steps_ += steps;
    if (Counts(kind)) counted_steps_ += steps;
  }

  // A checkpoint's counts, back.
  void Restore(int64_t counted_steps, int64_t total_env_steps) {
    counted_steps_ = counted_steps;
    total_env_steps_ = total_env_steps;
  }

  config::StepCounting mode() const { return mode_; }
  int64_t counted_steps() const { return counted_steps_; }      // j
  int64_t total_env_steps() const { return total_env_steps_; }  // every env step of training, counted or not

 private:
  config::StepCounting mode_;
  int64_t counted_steps_ = 0;
  int64_t total_env_steps_ = 0;
};

// The total env steps from j and the fitness steps taken, in `mode`: what the service's coordinator knows, since
// the learner counts j and the workers report their fitness steps. The same rule as StepAccounting::Record's.
inline int64_t TotalEnvSteps(config::StepCounting mode, int64_t counted_steps, int64_t fitness_steps) {
  return StepAccounting(mode).Counts(EpisodeKind::kFitness) ? counted_steps : counted_steps + fitness_steps;
}

}  // namespace lcerl::coordinator
