#include "rollout_worker/generation_tasks.h"

#include "rollout_worker/episode_runner.h"

namespace lcerl::rollout_worker {

double GenerationFitness(env::Env& env, const nn::MlpShape& shape, const float* params, uint64_t seed,
                         uint64_t generation, int episodes, int64_t* env_steps) {
  return EvaluateFitness(env, shape, params, Rng::Stream(seed, "fitness-reset", generation), episodes, env_steps);
}

MutationResult MutateChild(const nn::MlpShape& shape, const std::vector<float>& parent,
                           const std::vector<float>& states, double f_before, const MutationOptions& options,
                           uint64_t seed, uint64_t child_id, const FitnessFn& fitness) {
  const std::vector<float> sensitivity =
      Sensitivity(shape, parent.data(), states.data(), static_cast<int>(states.size() / shape.input_dim()));
  Rng mutation_rng = Rng::Stream(seed, "dopm", child_id);
  return ProximalMutate(shape, parent, sensitivity, f_before, options, mutation_rng, fitness);
}

MutationOptions MutationOptionsFromConfig(const config::LcerlConfig& lcerl) {
  MutationOptions mutation;
  mutation.mutation = lcerl.mutation();
  mutation.sigma = lcerl.mutation_sigma();
  mutation.secondary_sigma_factor = lcerl.secondary_sigma_factor();
  return mutation;
}

}  // namespace lcerl::rollout_worker
