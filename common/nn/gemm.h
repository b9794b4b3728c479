// The float32 products behind Mlp<float>, with fused epilogues (perf-notes.md: Eigen's GEMM reaches ~145 GFLOP/s
// in its kernel, packs both operands on every product and zero-fills the destination first).
//   C[m x n] = epilogue( sum_k A(i, k) * B(k, j) ),  A(i, k) = a[i * a_row + k * a_col],  B row-major (ldb), C
//   row-major (ldc). The B operand is read in place: Mlp's layouts (flat_params.h) are chosen so that every
//   product has a row-major B with the output columns contiguous.
// Sums run over k in order 0..k-1 for every element, independent of m, n and of how rows are split between
// threads, so results are deterministic. AVX-512 only (HasFastGemm()); elsewhere Mlp uses Eigen.
// Thread-safe: no shared state.
#pragma once

#include <cstdint>

namespace lcerl::nn {

enum class GemmEpilogue {
  kStore,         // C = sum
  kBias,          // C = sum + bias[j]
  kBiasRelu,      // C = max(sum + bias[j], 0)
  kMaskPositive,  // C = mask[i * ldmask + j] > 0 ? sum : 0 (the ReLU derivative from the layer's output)
};

struct GemmArgs {
  int m = 0, n = 0, k = 0;
  const float* a = nullptr;
  int64_t a_row = 0, a_col = 0;
  const float* b = nullptr;
  int64_t ldb = 0;
  float* c = nullptr;
  int64_t ldc = 0;
  GemmEpilogue epilogue = GemmEpilogue::kStore;
  const float* bias = nullptr;  // n values (kBias, kBiasRelu)
  const float* mask = nullptr;  // m x n, row stride ldmask (kMaskPositive)
  int64_t ldmask = 0;
};

bool HasFastGemm();
// Precondition: HasFastGemm().
void Gemm(const GemmArgs& args);
// dst[cols x rows] = src[rows x cols]^T, both row-major with the given row strides.
void Transpose(const float* src, int rows, int cols, int64_t ld_src, float* dst, int64_t ld_dst);

}  // namespace lcerl::nn
