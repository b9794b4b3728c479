#include "coordinator/erl_operators.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/nn/flat_params.h"

namespace lcerl::coordinator {

ErlMutationCounts ErlMutate(const nn::MlpShape& shape, const ErlMutationOptions& options, Rng& rng,
                            std::vector<float>* params) {
  ErlMutationCounts counts;
  const std::vector<nn::LayerOffsets> offsets = nn::ComputeLayerOffsets(shape);
  float* p = params->data();
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int64_t in = shape.sizes[l], out = shape.sizes[l + 1];
    const double gate = 2 * rng.Uniform01();
    if (rng.Uniform01() >= gate) continue;
    ++counts.matrices;
    const auto bound = static_cast<uint64_t>(std::ceil(options.fraction * static_cast<double>(in * out)));
    const uint64_t draws = bound == 0 ? 0 : rng.Below(bound);
    for (uint64_t d = 0; d < draws; ++d) {
      const auto o = static_cast<int64_t>(rng.Below(static_cast<uint64_t>(out)));
      const auto i = static_cast<int64_t>(rng.Below(static_cast<uint64_t>(in)));
      float& w = p[offsets[l].weight + i * out + o];
      const double kind = rng.Uniform01();
      double value = w;
      if (kind < options.super_probability) {
        value += rng.Normal() * options.super_strength * value, ++counts.super;
      } else if (kind < options.super_probability + options.reset_probability) {
        value = rng.Normal(), ++counts.reset;
      } else {
        value += rng.Normal() * options.strength * value, ++counts.normal;
      }
      w = static_cast<float>(std::clamp(value, -options.weight_limit, options.weight_limit));
    }
  }
  return counts;
}

void ErlCrossover(const nn::MlpShape& shape, Rng& rng, std::vector<float>* a, std::vector<float>* b) {
  const std::vector<nn::LayerOffsets> offsets = nn::ComputeLayerOffsets(shape);
  float* pa = a->data();
  float* pb = b->data();
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int64_t in = shape.sizes[l], out = shape.sizes[l + 1];
    const auto rows = static_cast<uint64_t>(out);
    const uint64_t row_copies = rng.Below(2 * rows);
    for (uint64_t c = 0; c < row_copies; ++c) {
      const bool into_a = rng.Uniform01() < 0.5;
      const auto o = static_cast<int64_t>(rng.Below(rows));
      const float* from = into_a ? pb : pa;
      float* to = into_a ? pa : pb;
      for (int64_t i = 0; i < in; ++i) to[offsets[l].weight + i * out + o] = from[offsets[l].weight + i * out + o];
    }
    const uint64_t bias_copies = rng.Below(rows);
    for (uint64_t c = 0; c < bias_copies; ++c) {
      const bool into_a = rng.Uniform01() < 0.5;
      const auto o = static_cast<int64_t>(rng.Below(rows));
      (into_a ? pa : pb)[offsets[l].bias + o] = (into_a ? pb : pa)[offsets[l].bias + o];
    }
  }
}

}  // namespace lcerl::coordinator
