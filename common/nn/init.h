// PyTorch's default nn.Linear initialisation: W and b uniform on +-1/sqrt(fan_in), drawn layer by layer, W before b,
// in flat-layout order, all from the caller's Rng stream (so every parameter follows from the run seed).
#pragma once

#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"

namespace lcerl::nn {

// params: ParamCount(shape) floats, overwritten.
void InitPyTorchDefault(const MlpShape& shape, Rng& rng, float* params);

}  // namespace lcerl::nn
