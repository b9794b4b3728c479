#include "common/nn/polyak.h"

namespace lcerl::nn {

void SoftUpdate(const float* online, float* target, int64_t count, float tau) {
  const float keep = 1.0f - tau;
#pragma omp simd
  for (int64_t k = 0; k < count; ++k) target[k] = tau * online[k] + keep * target[k];
}

}  // namespace lcerl::nn
