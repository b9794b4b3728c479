#include "common/episode/evaluation.h"

#include <cmath>
#include <vector>

namespace lcerl::episode {

EvalResult EvaluatePolicy(env::Env& env, const Policy& policy, uint64_t seed, int episodes) {
  const env::TaskSpec& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), action(spec.action_dim);
  std::vector<float> obs_f(spec.obs_dim), action_f(spec.action_dim);
  std::vector<double> returns;
  Rng reset = Rng::Stream(seed, "env-reset");
  EvalResult result;
  for (int e = 0; e < episodes; ++e) {
    env.Reset(reset, obs.data());
    double total = 0;
    for (;;) {
      for (int i = 0; i < spec.obs_dim; ++i) obs_f[i] = static_cast<float>(obs[i]);
      policy(obs_f.data(), action_f.data());
      for (int i = 0; i < spec.action_dim; ++i) action[i] = action_f[i];
      const env::StepResult step = env.Step(action.data(), obs.data());
      total += step.reward;
      ++result.env_steps;
      if (step.done()) break;
    }
    returns.push_back(total);
  }
  double sum = 0, sum_sq = 0;
  for (double r : returns) sum += r;
  result.return_mean = sum / episodes;
  for (double r : returns) sum_sq += (r - result.return_mean) * (r - result.return_mean);
  result.return_std = std::sqrt(sum_sq / episodes);
  return result;
}

}  // namespace lcerl::episode
