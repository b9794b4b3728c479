#include "common/nn/mlp.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace lcerl::nn {
namespace {

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstView = Eigen::Map<const RowMatrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using View = Eigen::Map<RowMatrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

template <typename T>
ConstView<T> CView(const T* data, int rows, int cols, int stride) {
  return ConstView<T>(data, rows, cols, Eigen::OuterStride<>(stride));
}
template <typename T>
View<T> MView(T* data, int rows, int cols, int stride) {
  return View<T>(data, rows, cols, Eigen::OuterStride<>(stride));
}

}  // namespace

template <typename T>
Mlp<T>::Mlp(const MlpShape& shape, int max_rows)
    : shape_(shape), max_rows_(max_rows), offsets_(ComputeLayerOffsets(shape)) {
  for (int l = 0; l < shape_.num_layers(); ++l) {
    activations_.emplace_back(static_cast<size_t>(max_rows) * shape_.sizes[l + 1]);
  }
  if (shape_.output == OutputActivation::kTanhScaled) output_.resize(static_cast<size_t>(max_rows) * shape_.output_dim());
  grad_a_.resize(static_cast<size_t>(max_rows) * shape_.max_width());
  grad_b_.resize(grad_a_.size());
}

template <typename T>
const T* Mlp<T>::Forward(const T* params, const T* input, int rows, int input_stride) {
  input_ = input;
  input_stride_ = input_stride;
  rows_ = rows;
  const int last = shape_.num_layers() - 1;
  for (int l = 0; l <= last; ++l) {
    const int in = shape_.sizes[l], out = shape_.sizes[l + 1];
    const T* x = l == 0 ? input : activations_[l - 1].data();
    const int x_stride = l == 0 ? input_stride : in;
    T* z = activations_[l].data();
    MView(z, rows, out, out).noalias() = CView(x, rows, in, x_stride) * CView(params + offsets_[l].weight, out, in, in).transpose();
    // Bias and activation in one pass over the product while it is still in cache.
    const T* b = params + offsets_[l].bias;
    if (l < last) {
      for (int r = 0; r < rows; ++r) {
        T* row = z + static_cast<size_t>(r) * out;
        for (int o = 0; o < out; ++o) row[o] = std::max(row[o] + b[o], T(0));
      }
    } else if (shape_.output == OutputActivation::kTanhScaled) {
      const T scale = static_cast<T>(shape_.max_action);
      for (int r = 0; r < rows; ++r) {
        T* row = z + static_cast<size_t>(r) * out;
        T* y = output_.data() + static_cast<size_t>(r) * out;
        for (int o = 0; o < out; ++o) {
          row[o] = std::tanh(row[o] + b[o]);
          y[o] = scale * row[o];
        }
      }
    } else {
      for (int r = 0; r < rows; ++r) {
        T* row = z + static_cast<size_t>(r) * out;
        for (int o = 0; o < out; ++o) row[o] += b[o];
      }
    }
  }
  return shape_.output == OutputActivation::kTanhScaled ? output_.data() : activations_[last].data();
}

template <typename T>
void Mlp<T>::Backward(const T* params, const T* d_output, T* param_grad, T* d_input, int input_col, int input_cols,
                      int d_input_stride) {
  const int rows = rows_;
  const int last = shape_.num_layers() - 1;
  T* dz = grad_a_.data();
  T* dh_below = grad_b_.data();
  // dz of the output layer.
  {
    const int out = shape_.output_dim();
    const size_t n = static_cast<size_t>(rows) * out;
    if (shape_.output == OutputActivation::kTanhScaled) {
      const T scale = static_cast<T>(shape_.max_action);
      const T* t = activations_[last].data();
      for (size_t k = 0; k < n; ++k) dz[k] = d_output[k] * scale * (T(1) - t[k] * t[k]);
    } else {
      std::memcpy(dz, d_output, n * sizeof(T));
    }
  }
  for (int l = last; l >= 0; --l) {
    const int in = shape_.sizes[l], out = shape_.sizes[l + 1];
    const T* x = l == 0 ? input_ : activations_[l - 1].data();
    const int x_stride = l == 0 ? input_stride_ : in;
    const auto dZ = CView(static_cast<const T*>(dz), rows, out, out);
    const auto W = CView(params + offsets_[l].weight, out, in, in);
    if (param_grad != nullptr) {
      MView(param_grad + offsets_[l].weight, out, in, in).noalias() = dZ.transpose() * CView(x, rows, in, x_stride);
      T* db = param_grad + offsets_[l].bias;
      std::fill(db, db + out, T(0));
      for (int r = 0; r < rows; ++r) {
        const T* row = dz + static_cast<size_t>(r) * out;
        for (int o = 0; o < out; ++o) db[o] += row[o];
      }
    }
    if (l > 0) {
      MView(dh_below, rows, in, in).noalias() = dZ * W;
      // ReLU mask of the layer below, from its output (h > 0 <=> z > 0), in place.
      const T* h = activations_[l - 1].data();
      const size_t n = static_cast<size_t>(rows) * in;
      for (size_t k = 0; k < n; ++k) dh_below[k] = h[k] > T(0) ? dh_below[k] : T(0);
      std::swap(dz, dh_below);
    } else if (d_input != nullptr) {
      MView(d_input, rows, input_cols, d_input_stride).noalias() = dZ * W.middleCols(input_col, input_cols);
    }
  }
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace lcerl::nn
