// A replay buffer of n random transitions for the learners' unit tests (tests/learner): observations and next
// observations uniform on [-1, 1], actions on [-max_action, max_action], rewards on [-1, 1], one in ten terminated,
// all from a fixed stream.
#pragma once

#include <vector>

#include "common/rng/rng.h"
#include "learner/replay_buffer.h"

namespace lcerl::testing {

inline learner::ReplayBuffer RandomTransitions(int n, int obs_dim, int act_dim, double max_action) {
  learner::ReplayBuffer buffer(n, obs_dim, act_dim);
  Rng rng(99);
  std::vector<float> obs(obs_dim), act(act_dim), next_obs(obs_dim);
  for (int i = 0; i < n; ++i) {
    for (float& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
    for (float& x : act) x = static_cast<float>(rng.Uniform(-max_action, max_action));
    for (float& x : next_obs) x = static_cast<float>(rng.Uniform(-1, 1));
    buffer.Add(obs.data(), act.data(), static_cast<float>(rng.Uniform(-1, 1)), next_obs.data(), rng.Uniform01() < 0.1);
  }
  return buffer;
}

}  // namespace lcerl::testing
