// Fixed inputs for the gradient checks of the networks and losses (tests/nn, tests/learner): parameters as PyTorch
// initialises them, and uniform random vectors, both in double and both following from a seed.
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/rng/rng.h"

namespace lcerl::testing {

inline std::vector<double> InitDouble(const nn::MlpShape& shape, uint64_t seed) {
  std::vector<float> p(nn::ParamCount(shape));
  Rng rng(seed);
  nn::InitPyTorchDefault(shape, rng, p.data());
  return std::vector<double>(p.begin(), p.end());
}

// n values uniform on [-scale, scale].
inline std::vector<double> RandomVector(size_t n, uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  std::vector<double> v(n);
  for (double& x : v) x = rng.Uniform(-scale, scale);
  return v;
}

}  // namespace lcerl::testing
