// Noise-free evaluation of a policy: the mean and (population) std of episode returns over a number of episodes,
// with resets drawn in sequence from Rng::Stream(seed, "env-reset") - the same episodes on every call, as
// sfujim/TD3 re-creates its evaluation env seeded seed + 100 each time. Not counted, not stored. Shared by the
// learner (the RL actor's curve rows), the workers (MEASURE tasks) and the reference runner.
// Thread safety: as the Env and the policy passed in.
#pragma once

#include <cstdint>
#include <functional>

#include "common/env/env.h"

namespace lcerl::episode {

struct EvalResult {
  double return_mean = 0;
  double return_std = 0;
  int64_t env_steps = 0;
};

// policy(obs, action): obs holds spec().obs_dim floats, action gets spec().action_dim floats (used as given).
using Policy = std::function<void(const float* obs, float* action)>;

EvalResult EvaluatePolicy(env::Env& env, const Policy& policy, uint64_t seed, int episodes);

}  // namespace lcerl::episode
