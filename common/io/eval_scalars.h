// The scalars of one learning-curve evaluation (a curve.csv row), under the tags every runner writes, so that
// TensorBoard shows the same charts for the reference runner, the embedded trainer and the service:
//   eval/rl_return, eval/rl_return_std          the RL actor's noise-free evaluation
//   eval/best_archive_return, ..._std           the best archive actor's (left out when there is none)
//   eval/max_return                             the better of the two: the run's output candidate
//   progress/total_env_steps, progress/wall_seconds
// Pure function; safe to call from any thread.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "common/io/scalar.h"

namespace lcerl::io {

struct EvalPoint {
  double rl_return_mean = 0, rl_return_std = 0;
  double best_archive_return_mean = NAN, best_archive_return_std = NAN;  // NaN: no archive actor (yet)
  int64_t total_env_steps = 0;
  double wall_seconds = 0;  // since the run started
};

std::vector<Scalar> EvalScalars(const EvalPoint& point);

// The learner's state at an evaluation, under the service learner's tags (coordinator/run_metrics.cc), so that a
// collapse of the curve can be read against the critic: learner/updates, learner/critic_loss (the latest update's,
// summed over critics), learner/mean_q (the latest actor update's mean Q1(s, pi(s))). Appended to *scalars.
// The two learner tags `lcerl report` charts (the paper's Fig. 9); the service's learner writes them too.
inline constexpr const char kCriticLossTag[] = "learner/critic_loss";
inline constexpr const char kMeanQTag[] = "learner/mean_q";
void AppendLearnerScalars(int64_t updates, double critic_loss, double mean_q, std::vector<Scalar>* scalars);

}  // namespace lcerl::io
