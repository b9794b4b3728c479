// Adam over a flat parameter vector with PyTorch's semantics (torch.optim.Adam, no weight decay, no amsgrad):
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2;  p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// as one fused loop (one pass over p, g, m, v). Owns m and v; not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "common/util/status.h"

namespace lcerl::nn {

struct AdamOptions {
  double lr = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

class Adam {
 public:
  Adam(int64_t size, const AdamOptions& options);

  // One step: params -= update(grad), or update(grad + grad_addend) if grad_addend is given (the learner's two
  // half-batch gradients, summed inside the same pass). All arrays hold size() floats.
  void Step(float* params, const float* grad, const float* grad_addend = nullptr);
  // Forget m, v and the step count (a fresh optimiser, e.g. for an SGD-mutated child).
  void Reset();
  // A checkpoint's optimiser state: m and v of size() floats and the step count. InvalidArgument on other sizes.
  Status Restore(const std::vector<float>& m, const std::vector<float>& v, int64_t steps);

  int64_t size() const { return static_cast<int64_t>(m_.size()); }
  int64_t steps() const { return steps_; }
  const AdamOptions& options() const { return options_; }
  const std::vector<float>& first_moment() const { return m_; }
  const std::vector<float>& second_moment() const { return v_; }

 private:
  AdamOptions options_;
  std::vector<float> m_, v_;
  int64_t steps_ = 0;
};

}  // namespace lcerl::nn
