#include "common/episode/evaluation.h"

#include <cmath>
#include <utility>
#include <vector>

namespace lcerl::episode {

EvalResult EvaluatePolicy(env::Env& env, const Policy& policy, uint64_t seed, int episodes,
                          const EvalObserver& observe) {
  const env::TaskSpec& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), next_obs(spec.obs_dim), action(spec.action_dim);
  std::vector<float> obs_f(spec.obs_dim), action_f(spec.action_dim);
  Rng reset = Rng::Stream(seed, "env-reset");
  EvalResult result;
  result.returns.reserve(episodes > 0 ? episodes : 0);
  for (int e = 0; e < episodes; ++e) {
    env.Reset(reset, obs.data());
    double total = 0;
    for (int t = 0;; ++t) {
      for (int i = 0; i < spec.obs_dim; ++i) obs_f[i] = static_cast<float>(obs[i]);
      policy(obs_f.data(), action_f.data());
      for (int i = 0; i < spec.action_dim; ++i) action[i] = action_f[i];
      const env::StepResult step = env.Step(action.data(), next_obs.data());
      total += step.reward;
      ++result.env_steps;
      if (observe) observe(EvalStep{e, t, obs.data(), action_f.data(), &step});
      obs.swap(next_obs);
      if (step.done()) break;
    }
    result.returns.push_back(total);
  }
  double sum = 0, sum_sq = 0;
  for (double r : result.returns) sum += r;
  result.return_mean = sum / episodes;
  for (double r : result.returns) sum_sq += (r - result.return_mean) * (r - result.return_mean);
  result.return_std = std::sqrt(sum_sq / episodes);
  return result;
}

}  // namespace lcerl::episode
