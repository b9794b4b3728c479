#include "common/nn/gemm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace lcerl::nn {
namespace {

TEST(GemmTest, TransposeAnyShape) {
  for (auto [rows, cols] : {std::pair{16, 16}, std::pair{256, 256}, std::pair{37, 53}, std::pair{1, 17}, std::pair{23, 256}}) {
    const int ld_src = cols + 3, ld_dst = rows + 5;
    std::vector<float> src(static_cast<size_t>(rows) * ld_src), dst(static_cast<size_t>(cols) * ld_dst, -1.0f);
    for (size_t k = 0; k < src.size(); ++k) src[k] = static_cast<float>(k);
    Transpose(src.data(), rows, cols, ld_src, dst.data(), ld_dst);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) ASSERT_EQ(dst[c * ld_dst + r], src[r * ld_src + c]) << rows << "x" << cols;
    }
  }
}

TEST(GemmTest, EpiloguesOnAnOddShape) {
  if (!HasFastGemm()) GTEST_SKIP() << "no AVX-512: Mlp<float> uses Eigen";
  const int m = 19, n = 37, k = 11;
  std::vector<float> a(m * k), b(k * n), bias(n), mask(m * n);
  for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>((i * 7) % 13) - 6.0f;
  for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<float>((i * 5) % 11) - 5.0f;
  for (int j = 0; j < n; ++j) bias[j] = static_cast<float>(j % 5) - 2.0f;
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = i % 3 == 0 ? 0.0f : 1.0f;
  for (GemmEpilogue e : {GemmEpilogue::kStore, GemmEpilogue::kBias, GemmEpilogue::kBiasRelu, GemmEpilogue::kMaskPositive}) {
    std::vector<float> c(m * (n + 1), 99.0f);
    GemmArgs g;
    g.m = m, g.n = n, g.k = k;
    g.a = a.data(), g.a_row = k, g.a_col = 1;
    g.b = b.data(), g.ldb = n;
    g.c = c.data(), g.ldc = n + 1;
    g.epilogue = e;
    g.bias = bias.data();
    g.mask = mask.data(), g.ldmask = n;
    Gemm(g);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        float sum = 0;  // small integers: exact in any order
        for (int kk = 0; kk < k; ++kk) sum += a[i * k + kk] * b[kk * n + j];
        if (e == GemmEpilogue::kBias || e == GemmEpilogue::kBiasRelu) sum += bias[j];
        if (e == GemmEpilogue::kBiasRelu) sum = std::max(sum, 0.0f);
        if (e == GemmEpilogue::kMaskPositive && !(mask[i * n + j] > 0)) sum = 0;
        ASSERT_EQ(c[i * (n + 1) + j], sum) << i << "," << j;
      }
      ASSERT_EQ(c[i * (n + 1) + n], 99.0f);  // nothing written past n
    }
  }
}

}  // namespace
}  // namespace lcerl::nn
