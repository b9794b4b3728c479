// Sampling states (observations) from the shared replay buffer D or the RL actor's personal buffer P, for DOPM's
// sensitivity (N_M from P, without replacement: spec), clustering's behaviour vectors (l from D) and SGD mutation
// batches (from D). Without replacement the count is capped at the buffer's size (a short buffer early in a run
// without late start); with replacement it is exact. Draws only from the caller's Rng. Thread-safe for distinct
// outputs and Rngs (the buffers are only read).
#pragma once

#include <cstdint>
#include <vector>

#include "common/rng/rng.h"
#include "learner/personal_buffer.h"
#include "learner/replay_buffer.h"

namespace lcerl::learner {

// Slot indices in [0, size): count of them uniformly with replacement, or min(count, size) distinct ones (partial
// Fisher-Yates) without.
std::vector<int64_t> SampleSlots(int64_t size, int64_t count, bool with_replacement, Rng& rng);

// The states of the sampled slots, row-major (rows x obs_dim); rows = returned size / obs_dim.
std::vector<float> SampleStates(const ReplayBuffer& buffer, int64_t count, bool with_replacement, Rng& rng);
std::vector<float> SampleStates(const PersonalBuffer& buffer, int64_t count, bool with_replacement, Rng& rng);

}  // namespace lcerl::learner
