// Mlp<T>: forward and backward passes of an MlpShape network over a batch, with preallocated workspaces.
// Batch-major: a batch is `rows` rows of features; inputs may be strided (e.g. the observation columns of a
// critic's input), outputs and gradients are contiguous. Parameters live outside, in the flat layout
// (flat_params.h), so one Mlp serves any parameter vector of its shape (online, target, mutated children).
// No allocation after construction. T is float for training, double for gradient checks.
// Not thread-safe: one Mlp per thread; different Mlp objects may run concurrently on shared const params.
#pragma once

#include <vector>

#include "common/nn/flat_params.h"
#include "common/nn/mlp_shape.h"

namespace lcerl::nn {

template <typename T>
class Mlp {
 public:
  // max_rows: the largest batch Forward will see.
  Mlp(const MlpShape& shape, int max_rows);

  const MlpShape& shape() const { return shape_; }
  int max_rows() const { return max_rows_; }

  // Runs the network on rows input rows (row r at input + r * input_stride, input_dim() values) and returns the
  // rows x output_dim() output, valid until the next Forward. Keeps the activations and the input pointer for
  // Backward, so input must stay unchanged until then.
  const T* Forward(const T* params, const T* input, int rows, int input_stride);

  // Back-propagates dLoss/doutput (rows x output_dim(), contiguous) through the last Forward (same params).
  // param_grad: if non-null, ParamCount(shape) values overwritten with dLoss/dparams (flat layout).
  // d_input: if non-null, columns [input_col, input_col + input_cols) of dLoss/dinput are written, row stride
  // d_input_stride (the actor loss needs only the action columns of the critic's input).
  void Backward(const T* params, const T* d_output, T* param_grad, T* d_input = nullptr, int input_col = 0,
                int input_cols = 0, int d_input_stride = 0);

 private:
  MlpShape shape_;
  int max_rows_;
  std::vector<LayerOffsets> offsets_;
  std::vector<std::vector<T>> activations_;  // per layer, rows x out_l: ReLU output, or tanh(z) for the actor's last
  std::vector<T> output_;                    // max_action * tanh(z) when the output is tanh-scaled
  std::vector<T> grad_a_, grad_b_;           // ping-pong dLoss/d(pre-activation) buffers, max_rows x max_width
  std::vector<T> weight_rows_;               // W [out x in] transposed from the stored W^T, for dX = dZ W
  const T* input_ = nullptr;
  int input_stride_ = 0;
  int rows_ = 0;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace lcerl::nn
