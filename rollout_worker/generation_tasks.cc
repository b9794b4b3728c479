#include "rollout_worker/generation_tasks.h"

#include <algorithm>

#include "common/rng/lcerl_streams.h"

namespace lcerl::rollout_worker {

double GenerationFitness(env::Env& env, const nn::MlpShape& shape, const float* params, uint64_t seed,
                         uint64_t generation, int episodes, int64_t* env_steps) {
  return EvaluateFitness(env, shape, params, Rng::Stream(seed, streams::kFitnessReset, generation), episodes, env_steps);
}

MutationResult MutateChild(const nn::MlpShape& shape, const std::vector<float>& parent,
                           const std::vector<float>& states, double f_before, const MutationOptions& options,
                           uint64_t seed, uint64_t child_id, const FitnessFn& fitness) {
  const std::vector<float> sensitivity =
      Sensitivity(shape, parent.data(), states.data(), static_cast<int>(states.size() / shape.input_dim()));
  Rng mutation_rng = Rng::Stream(seed, streams::kDopm, child_id);
  return ProximalMutate(shape, parent, sensitivity, f_before, options, mutation_rng, fitness);
}

ElitePolicy::ElitePolicy(const nn::MlpShape& shape, const float* params, const env::TaskSpec& spec,
                         double exploration_noise, uint64_t seed, uint64_t elite_task)
    : policy_(shape, params, spec),
      spec_(spec),
      noise_std_(exploration_noise * spec.action_high.at(0)),
      reset_rng_(Rng::Stream(seed, streams::kEliteReset, elite_task)),
      noise_rng_(Rng::Stream(seed, streams::kEliteNoise, elite_task)) {}

void ElitePolicy::operator()(const float* obs, float* action) {
  policy_(obs, action);
  if (noise_std_ <= 0) return;  // Algorithm 1 line 28: the elite as it is
  for (int i = 0; i < spec_.action_dim; ++i) {
    const double noisy = action[i] + noise_rng_.Normal(0.0, noise_std_);
    action[i] = static_cast<float>(std::clamp(noisy, spec_.action_low[i], spec_.action_high[i]));
  }
}

MutationOptions MutationOptionsFromConfig(const config::LcerlConfig& lcerl) {
  MutationOptions mutation;
  mutation.mutation = lcerl.mutation();
  mutation.sigma = lcerl.mutation_sigma();
  mutation.secondary_sigma_factor = lcerl.secondary_sigma_factor();
  return mutation;
}

}  // namespace lcerl::rollout_worker
