// First, before Eigen: see the header (GCC 12 warnings from its own AVX-512 header).
#include "common/nn/x86_intrinsics.h"

#include "common/nn/mlp.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "common/nn/gemm.h"

namespace lcerl::nn {
namespace {

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstView = Eigen::Map<const RowMatrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using View = Eigen::Map<RowMatrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

template <typename T>
ConstView<T> CView(const T* data, int rows, int cols, int64_t stride) {
  return ConstView<T>(data, rows, cols, Eigen::OuterStride<>(stride));
}
template <typename T>
View<T> MView(T* data, int rows, int cols, int64_t stride) {
  return View<T>(data, rows, cols, Eigen::OuterStride<>(stride));
}

// Mlp<float> on AVX-512 uses gemm.h with fused epilogues; double (gradient checks) and portable builds use Eigen.
template <typename T>
bool UseFastGemm() {
  if constexpr (std::is_same_v<T, float>) {
    return HasFastGemm();
  } else {
    return false;
  }
}

}  // namespace

template <typename T>
Mlp<T>::Mlp(const MlpShape& shape, int max_rows)
    : shape_(shape), max_rows_(max_rows), offsets_(ComputeLayerOffsets(shape)) {
  int64_t largest_weight = 0;
  for (int l = 0; l < shape_.num_layers(); ++l) {
    activations_.emplace_back(static_cast<size_t>(max_rows) * shape_.sizes[l + 1]);
    largest_weight = std::max<int64_t>(largest_weight, static_cast<int64_t>(shape_.sizes[l]) * shape_.sizes[l + 1]);
  }
  if (shape_.output == OutputActivation::kTanhScaled) output_.resize(static_cast<size_t>(max_rows) * shape_.output_dim());
  grad_a_.resize(static_cast<size_t>(max_rows) * shape_.max_width());
  grad_b_.resize(grad_a_.size());
  if (UseFastGemm<T>()) weight_rows_.resize(largest_weight);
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
    const T* w = params + offsets_[l].weight;  // W^T, [in x out] row-major
    const T* b = params + offsets_[l].bias;
    if constexpr (std::is_same_v<T, float>) {
      if (UseFastGemm<T>()) {
        GemmArgs g;
        g.m = rows, g.n = out, g.k = in;
        g.a = x, g.a_row = x_stride, g.a_col = 1;
        g.b = w, g.ldb = out;
        g.c = z, g.ldc = out;
        g.epilogue = l < last ? GemmEpilogue::kBiasRelu : GemmEpilogue::kBias;
        g.bias = b;
        Gemm(g);
      }
    }
    if (!UseFastGemm<T>()) {
      MView(z, rows, out, out).noalias() = CView(x, rows, in, x_stride) * CView(w, in, out, out);
      // Bias and activation in one pass over the product while it is still in cache.
      for (int r = 0; r < rows; ++r) {
        T* row = z + static_cast<size_t>(r) * out;
        if (l < last) {
          for (int o = 0; o < out; ++o) row[o] = std::max(row[o] + b[o], T(0));
        } else {
          for (int o = 0; o < out; ++o) row[o] += b[o];
        }
      }
    }
  }
  if (shape_.output != OutputActivation::kTanhScaled) return activations_[last].data();
  const T scale = static_cast<T>(shape_.max_action);
  T* t = activations_[last].data();
  const size_t n = static_cast<size_t>(rows) * shape_.output_dim();
  for (size_t k = 0; k < n; ++k) {
    t[k] = std::tanh(t[k]);
    output_[k] = scale * t[k];
  }
  return output_.data();
}

template <typename T>
void Mlp<T>::Backward(const T* params, const T* d_output, T* param_grad, T* d_input, int input_col, int input_cols,
                      int d_input_stride) {
  const int rows = rows_;
  const int last = shape_.num_layers() - 1;
  T* dz = grad_a_.data();
  T* dh_below = grad_b_.data();
  {
    const size_t n = static_cast<size_t>(rows) * shape_.output_dim();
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
    const T* w = params + offsets_[l].weight;
    const bool need_input_grad = l > 0 || d_input != nullptr;
    if (param_grad != nullptr) {
      T* db = param_grad + offsets_[l].bias;
      std::fill(db, db + out, T(0));
      for (int r = 0; r < rows; ++r) {
        const T* row = dz + static_cast<size_t>(r) * out;
        for (int o = 0; o < out; ++o) db[o] += row[o];
      }
    }
    if constexpr (std::is_same_v<T, float>) {
      if (UseFastGemm<T>()) {
        if (param_grad != nullptr) {  // dW^T [in x out] = X^T dZ
          GemmArgs g;
          g.m = in, g.n = out, g.k = rows;
          g.a = x, g.a_row = 1, g.a_col = x_stride;
          g.b = dz, g.ldb = out;
          g.c = param_grad + offsets_[l].weight, g.ldc = out;
          Gemm(g);
        }
        if (need_input_grad) {  // dX = dZ W, with W [out x in] row-major transposed from the stored W^T
          const int first = l > 0 ? 0 : input_col;
          const int count = l > 0 ? in : input_cols;
          Transpose(w + static_cast<int64_t>(first) * out, count, out, out, weight_rows_.data(), count);
          GemmArgs g;
          g.m = rows, g.n = count, g.k = out;
          g.a = dz, g.a_row = out, g.a_col = 1;
          g.b = weight_rows_.data(), g.ldb = count;
          if (l > 0) {
            g.c = dh_below, g.ldc = in;
            g.epilogue = GemmEpilogue::kMaskPositive;  // ReLU of the layer below, from its output (h > 0 <=> z > 0)
            g.mask = activations_[l - 1].data(), g.ldmask = in;
          } else {
            g.c = d_input, g.ldc = d_input_stride;
          }
          Gemm(g);
        }
        if (l > 0) std::swap(dz, dh_below);
        continue;
      }
    }
    const auto dZ = CView(static_cast<const T*>(dz), rows, out, out);
    const auto WT = CView(w, in, out, out);
    if (param_grad != nullptr) {
      MView(param_grad + offsets_[l].weight, in, out, out).noalias() = CView(x, rows, in, x_stride).transpose() * dZ;
    }
    if (l > 0) {
      MView(dh_below, rows, in, in).noalias() = dZ * WT.transpose();
      const T* h = activations_[l - 1].data();
      const size_t n = static_cast<size_t>(rows) * in;
      for (size_t k = 0; k < n; ++k) dh_below[k] = h[k] > T(0) ? dh_below[k] : T(0);
      std::swap(dz, dh_below);
    } else if (d_input != nullptr) {
      MView(d_input, rows, input_cols, d_input_stride).noalias() = dZ * WT.middleRows(input_col, input_cols).transpose();
    }
  }
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace lcerl::nn
