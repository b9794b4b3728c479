#include "common/episode/episode_runner.h"

#include <algorithm>

namespace lcerl::episode {

EpisodeResult RunEpisode(env::Env& env, Rng& reset_rng, const ActionFn& act, const StepFn& on_step) {
  const env::TaskSpec& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), action(spec.action_dim);
  std::vector<float> obs_f(spec.obs_dim), next_obs_f(spec.obs_dim), action_f(spec.action_dim);
  env.Reset(reset_rng, obs.data());
  for (int i = 0; i < spec.obs_dim; ++i) obs_f[i] = static_cast<float>(obs[i]);
  EpisodeResult result;
  for (;;) {
    act(obs_f.data(), action_f.data());
    for (int i = 0; i < spec.action_dim; ++i) action[i] = action_f[i];
    const env::StepResult step = env.Step(action.data(), obs.data());
    for (int i = 0; i < spec.obs_dim; ++i) next_obs_f[i] = static_cast<float>(obs[i]);
    result.episode_return += step.reward;
    ++result.steps;
    result.terminated = step.terminated;
    result.truncated = step.truncated;
    if (on_step) {
      const StepRecord record{obs_f.data(), action_f.data(), static_cast<float>(step.reward), next_obs_f.data(),
                              step.terminated, step.truncated, result.episode_return};
      if (!on_step(record)) {
        result.stopped = !step.done();
        break;
      }
    }
    if (step.done()) break;
    obs_f.swap(next_obs_f);
  }
  return result;
}

ActorPolicy::ActorPolicy(const nn::MlpShape& shape, const float* params, const env::TaskSpec& spec,
                         double exploration_std, Rng* noise_rng)
    : mlp_(shape, 1),
      params_(params),
      low_(spec.action_low),
      high_(spec.action_high),
      exploration_std_(exploration_std),
      noise_rng_(noise_rng) {}

void ActorPolicy::operator()(const float* obs, float* action) {
  const int act_dim = mlp_.shape().output_dim();
  const float* out = mlp_.Forward(params_, obs, 1, mlp_.shape().input_dim());
  if (exploration_std_ <= 0 || noise_rng_ == nullptr) {
    std::copy(out, out + act_dim, action);
    return;
  }
  for (int i = 0; i < act_dim; ++i) {
    const double noisy = out[i] + noise_rng_->Normal(0.0, exploration_std_);
    action[i] = static_cast<float>(std::clamp(noisy, low_[i], high_[i]));
  }
}

double EvaluateFitness(env::Env& env, const nn::MlpShape& shape, const float* params, Rng reset_rng, int episodes,
                       int64_t* env_steps) {
  ActorPolicy policy(shape, params, env.spec());
  const ActionFn act = [&policy](const float* obs, float* action) { policy(obs, action); };
  double sum = 0;
  for (int e = 0; e < episodes; ++e) {
    const EpisodeResult episode = RunEpisode(env, reset_rng, act);
    sum += episode.episode_return;
    if (env_steps != nullptr) *env_steps += episode.steps;
  }
  return episodes > 0 ? sum / episodes : 0.0;
}

}  // namespace lcerl::episode
