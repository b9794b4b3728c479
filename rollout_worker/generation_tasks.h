// What a generation asks of a rollout worker, as one function each, so that the reference runner and a worker
// compute the same thing from the same named streams: the fitness of an actor in generation g (Algorithm 1 line 18,
// every candidate of g reset from ("fitness-reset", g): common random numbers [R]) and a proximal child (DOPM or
// the ablation) with sensitivity states from the learner's personal buffer and x from ("dopm", child id).
// Thread safety: as the Env and callbacks passed in.
#pragma once

#include <cstdint>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/env/env.h"
#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"
#include "rollout_worker/dopm.h"
#include "rollout_worker/episode_runner.h"

namespace lcerl::rollout_worker {

// Mean return of `episodes` noise-free episodes; *env_steps gets their steps added.
double GenerationFitness(env::Env& env, const nn::MlpShape& shape, const float* params, uint64_t seed,
                         uint64_t generation, int episodes, int64_t* env_steps);

// The child's mutation: sensitivity on states (rows x input size), then ProximalMutate with each candidate's
// fitness from `fitness`.
MutationResult MutateChild(const nn::MlpShape& shape, const std::vector<float>& parent,
                           const std::vector<float>& states, double f_before, const MutationOptions& options,
                           uint64_t seed, uint64_t child_id, const FitnessFn& fitness);

// An elite's episode (Algorithm 1 lines 27-34): reset from ("elite-reset", elite task), actions from the actor as
// it is, or (lcerl.elite_exploration_noise > 0) plus N(0, (noise * action bound)^2) from ("elite-noise", elite task),
// clipped to the bounds. params must outlive it. Not thread-safe.
class ElitePolicy {
 public:
  ElitePolicy(const nn::MlpShape& shape, const float* params, const env::TaskSpec& spec,
              double exploration_noise, uint64_t seed, uint64_t elite_task);
  void operator()(const float* obs, float* action);
  Rng& reset_rng() { return reset_rng_; }

 private:
  ActorPolicy policy_;
  const env::TaskSpec& spec_;
  double noise_std_;
  Rng reset_rng_, noise_rng_;
};

// lcerl.mutation / mutation_sigma / secondary_sigma_factor.
MutationOptions MutationOptionsFromConfig(const config::LcerlConfig& lcerl);

}  // namespace lcerl::rollout_worker
