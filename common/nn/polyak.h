// Soft (Polyak) target update, one fused loop over the flat vectors: target = tau * online + (1 - tau) * target,
// as sfujim/TD3. Thread-safe on disjoint ranges (the learner splits a vector between two threads).
#pragma once

#include <cstdint>

namespace lcerl::nn {

void SoftUpdate(const float* online, float* target, int64_t count, float tau);

}  // namespace lcerl::nn
