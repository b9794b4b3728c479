#include "common/io/eval_scalars.h"

#include <algorithm>

namespace lcerl::io {

std::vector<Scalar> EvalScalars(const EvalPoint& p) {
  std::vector<Scalar> s = {{"eval/rl_return", p.rl_return_mean}, {"eval/rl_return_std", p.rl_return_std}};
  double max_return = p.rl_return_mean;
  if (std::isfinite(p.best_archive_return_mean)) {
    s.push_back({"eval/best_archive_return", p.best_archive_return_mean});
    s.push_back({"eval/best_archive_return_std", p.best_archive_return_std});
    max_return = std::max(max_return, p.best_archive_return_mean);
  }
  s.push_back({"eval/max_return", max_return});
  s.push_back({"progress/total_env_steps", static_cast<double>(p.total_env_steps)});
  s.push_back({"progress/wall_seconds", p.wall_seconds});
  return s;
}

void AppendLearnerScalars(int64_t updates, double critic_loss, double mean_q, std::vector<Scalar>* scalars) {
  scalars->push_back({"learner/updates", static_cast<double>(updates)});
  scalars->push_back({kCriticLossTag, critic_loss});
  scalars->push_back({kMeanQTag, mean_q});
}

}  // namespace lcerl::io
