// Noise-free evaluation of a policy: the mean and (population) std of episode returns over a number of episodes,
// with resets drawn in sequence from Rng::Stream(seed, "env-reset") - the same episodes on every call, as
// sfujim/TD3 re-creates its evaluation env seeded seed + 100 each time. Not counted, not stored. Shared by the
// learner (the RL actor's curve rows), the workers (MEASURE tasks), the reference runner and `lcerl eval`, so a
// saved actor's re-evaluation runs the very episodes its run measured.
// Thread safety: as the Env, the policy and the observer passed in.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/env/env.h"

namespace lcerl::episode {

struct EvalResult {
  double return_mean = 0;
  double return_std = 0;
  int64_t env_steps = 0;
  std::vector<double> returns;  // [episodes] each episode's return, in episode order
};

// policy(obs, action): obs holds spec().obs_dim floats, action gets spec().action_dim floats (used as given).
using Policy = std::function<void(const float* obs, float* action)>;

// One step of an evaluation, as an observer sees it (e.g. to record a trajectory); pointers valid during the call.
struct EvalStep {
  int episode = 0;                          // 0-based
  int step = 0;                             // 0-based within the episode
  const double* obs = nullptr;              // [obs_dim] the observation the policy acted on (it saw it as float)
  const float* action = nullptr;            // [action_dim] what the policy returned
  const env::StepResult* result = nullptr;  // reward (summed into the return in this order), terminated, truncated
};
using EvalObserver = std::function<void(const EvalStep& step)>;

// observe, if set, is called after every step; it does not change what is evaluated.
EvalResult EvaluatePolicy(env::Env& env, const Policy& policy, uint64_t seed, int episodes,
                          const EvalObserver& observe = nullptr);

}  // namespace lcerl::episode
