// The flat parameter vector: the one layout in which a network's parameters are stored, optimised (Adam and Polyak
// run as single loops over it), published on the DDS weight topics and saved in actor files.
//
// Layout version kFlatParamsLayoutVersion = 1: for each layer l = 0..L-1 in order, W_l row-major
// [out_l x in_l] (W[o][i] at o * in_l + i), then b_l [out_l]. No padding. A receiver checks the version and
// ParamCount(shape) before interpreting a vector.
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/mlp_shape.h"

namespace lcerl::nn {

inline constexpr uint32_t kFlatParamsLayoutVersion = 1;

struct LayerOffsets {
  int64_t weight;  // index of W_l[0][0]
  int64_t bias;    // index of b_l[0]
};

int64_t ParamCount(const MlpShape& shape);
// Offsets of every layer, in order.
std::vector<LayerOffsets> ComputeLayerOffsets(const MlpShape& shape);

}  // namespace lcerl::nn
