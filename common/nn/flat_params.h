// The flat parameter vector: the one layout in which a network's parameters are stored, optimised (Adam and Polyak
// run as single loops over it), published on the DDS weight topics and saved in actor files.
//
// Layout version kFlatParamsLayoutVersion = 1: for each layer l = 0..L-1 in order, W_l column-major, i.e. W_l^T
// row-major [in_l x out_l] (W[o][i], the weight from input i to output o, at i * out_l + o), then b_l [out_l].
// No padding. (PyTorch's nn.Linear.weight is [out x in] row-major: transpose on import/export.) Why column-major:
// the forward product and the weight gradient then read and write the weights with the output index contiguous,
// in place, without packing (gemm.h). A receiver checks the version and ParamCount(shape) before interpreting a
// vector.
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/mlp_shape.h"

namespace lcerl::nn {

inline constexpr uint32_t kFlatParamsLayoutVersion = 1;

struct LayerOffsets {
  int64_t weight;  // index of W_l[0][0]; W_l[o][i] at weight + i * out_l + o
  int64_t bias;    // index of b_l[0]
};

int64_t ParamCount(const MlpShape& shape);
// Offsets of every layer, in order.
std::vector<LayerOffsets> ComputeLayerOffsets(const MlpShape& shape);

}  // namespace lcerl::nn
