#include "common/nn/adam.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lcerl::nn {

Adam::Adam(int64_t size, const AdamOptions& options) : options_(options), m_(size, 0.0f), v_(size, 0.0f) {}

void Adam::Reset() {
  std::fill(m_.begin(), m_.end(), 0.0f);
  std::fill(v_.begin(), v_.end(), 0.0f);
  steps_ = 0;
}

Status Adam::Restore(const std::vector<float>& m, const std::vector<float>& v, int64_t steps) {
  if (m.size() != m_.size() || v.size() != v_.size() || steps < 0)
    return Status::InvalidArgument("Adam state of " + std::to_string(m.size()) + "/" + std::to_string(v.size()) +
                                   " values for " + std::to_string(m_.size()) + " parameters");
  m_ = m;
  v_ = v;
  steps_ = steps;
  return Status::OK();
}

void Adam::Step(float* params, const float* grad, const float* grad_addend) {
  ++steps_;
  // The per-step scalars in double, as PyTorch computes them on the host in Python floats.
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  const float step_size = static_cast<float>(options_.lr / correction1);
  const float inv_sqrt_correction2 = static_cast<float>(1.0 / std::sqrt(correction2));
  const float b1 = static_cast<float>(options_.beta1), one_minus_b1 = static_cast<float>(1.0 - options_.beta1);
  const float b2 = static_cast<float>(options_.beta2), one_minus_b2 = static_cast<float>(1.0 - options_.beta2);
  const float eps = static_cast<float>(options_.eps);
  float* m = m_.data();
  float* v = v_.data();
  const int64_t n = size();
  auto run = [&](auto gradient_at) {
#pragma omp simd
    for (int64_t k = 0; k < n; ++k) {
      const float g = gradient_at(k);
      const float mk = b1 * m[k] + one_minus_b1 * g;
      const float vk = b2 * v[k] + one_minus_b2 * g * g;
      m[k] = mk;
      v[k] = vk;
      params[k] -= step_size * mk / (std::sqrt(vk) * inv_sqrt_correction2 + eps);
    }
  };
  if (grad_addend == nullptr) {
    run([grad](int64_t k) { return grad[k]; });
  } else {
    run([grad, grad_addend](int64_t k) { return grad[k] + grad_addend[k]; });
  }
}

}  // namespace lcerl::nn
