#include "common/nn/mlp_shape.h"

#include <algorithm>
#include <cmath>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/util/text.h"

namespace lcerl::nn {

int MlpShape::max_width() const { return *std::max_element(sizes.begin(), sizes.end()); }

Status MlpShape::Validate() const {
  if (sizes.size() < 2) return Status::InvalidArgument("MLP needs at least an input and an output width");
  if (sizes.size() > kMaxMlpLayers + 1)
    return Status::InvalidArgument("MLP of " + std::to_string(sizes.size() - 1) + " layers: at most " +
                                   std::to_string(kMaxMlpLayers));
  for (int width : sizes) {
    if (width <= 0) return Status::InvalidArgument("MLP layer width " + std::to_string(width) + " is not positive");
    if (width > kMaxMlpWidth)
      return Status::InvalidArgument("MLP layer width " + std::to_string(width) + " is above the limit " +
                                     std::to_string(kMaxMlpWidth));
  }
  if (output == OutputActivation::kTanhScaled && !(max_action > 0.0f && std::isfinite(max_action))) {
    return Status::InvalidArgument("MLP max_action must be positive and finite, got " + NumberText(max_action));
  }
  return Status::OK();
}

MlpShape ActorShape(int obs_dim, int act_dim, float max_action, const std::vector<int>& hidden) {
  MlpShape shape;
  shape.sizes.push_back(obs_dim);
  shape.sizes.insert(shape.sizes.end(), hidden.begin(), hidden.end());
  shape.sizes.push_back(act_dim);
  shape.output = OutputActivation::kTanhScaled;
  shape.max_action = max_action;
  return shape;
}

MlpShape CriticShape(int obs_dim, int act_dim, const std::vector<int>& hidden) {
  MlpShape shape;
  shape.sizes.push_back(obs_dim + act_dim);
  shape.sizes.insert(shape.sizes.end(), hidden.begin(), hidden.end());
  shape.sizes.push_back(1);
  return shape;
}

int64_t ParamCount(const MlpShape& shape) {
  int64_t count = 0;
  for (int l = 0; l < shape.num_layers(); ++l) {
    count += static_cast<int64_t>(shape.sizes[l + 1]) * (static_cast<int64_t>(shape.sizes[l]) + 1);
  }
  return count;
}

std::vector<LayerOffsets> ComputeLayerOffsets(const MlpShape& shape) {
  std::vector<LayerOffsets> offsets;
  int64_t at = 0;
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int64_t in = shape.sizes[l], out = shape.sizes[l + 1];
    offsets.push_back({at, at + out * in});
    at += out * (in + 1);
  }
  return offsets;
}

void InitPyTorchDefault(const MlpShape& shape, Rng& rng, float* params) {
  const std::vector<LayerOffsets> offsets = ComputeLayerOffsets(shape);
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int64_t in = shape.sizes[l], out = shape.sizes[l + 1];
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    for (int64_t k = 0; k < out * in; ++k) params[offsets[l].weight + k] = static_cast<float>(rng.Uniform(-bound, bound));
    for (int64_t k = 0; k < out; ++k) params[offsets[l].bias + k] = static_cast<float>(rng.Uniform(-bound, bound));
  }
}

}  // namespace lcerl::nn
