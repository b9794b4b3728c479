// First: see the header (GCC 12 warnings from its own AVX-512 header).
#include "common/nn/x86_intrinsics.h"

#include "common/nn/gemm.h"

#include <algorithm>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace lcerl::nn {

#if defined(__AVX512F__)
namespace {

constexpr int kRows = 8;  // rows of C per micro-kernel call: 8 x 2 accumulators of 16 floats

inline __mmask16 TailMask(int count) {
  return count >= 16 ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << std::max(count, 0)) - 1u);
}

template <GemmEpilogue E>
inline __m512 Finish(__m512 sum, const GemmArgs& g, int row, int col, __mmask16 lanes) {
  if constexpr (E == GemmEpilogue::kBias || E == GemmEpilogue::kBiasRelu) {
    sum = _mm512_add_ps(sum, _mm512_maskz_loadu_ps(lanes, g.bias + col));
    if constexpr (E == GemmEpilogue::kBiasRelu) sum = _mm512_max_ps(sum, _mm512_setzero_ps());
  } else if constexpr (E == GemmEpilogue::kMaskPositive) {
    const __m512 h = _mm512_maskz_loadu_ps(lanes, g.mask + static_cast<int64_t>(row) * g.ldmask + col);
    const __mmask16 positive = _mm512_cmp_ps_mask(h, _mm512_setzero_ps(), _CMP_GT_OQ);
    sum = _mm512_maskz_mov_ps(positive, sum);
  }
  return sum;
}

// C[row0 .. row0 + R) x [col0 .. col0 + 16 V): R x V accumulators, B panel rows streamed from L1.
template <int R, int V, GemmEpilogue E>
void MicroKernel(const GemmArgs& g, int row0, int col0) {
  // Everything the k loop touches in locals, loops fully unrolled: the 16 accumulators must live in registers
  // (GCC spills them to the stack otherwise, and the kernel runs at a third of its speed).
  const __mmask16 mask0 = TailMask(g.n - col0);
  const __mmask16 mask1 = TailMask(g.n - col0 - 16);
  const int k = g.k;
  const int64_t a_row = g.a_row, a_col = g.a_col, ldb = g.ldb;
  const float* a_rows[R];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) a_rows[r] = g.a + static_cast<int64_t>(row0 + r) * a_row;
  __m512 acc[R][V];
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[r][v] = _mm512_setzero_ps();
  }
  const float* b = g.b + col0;
  int64_t a_offset = 0;
  for (int kk = 0; kk < k; ++kk) {
    const __m512 b0 = _mm512_maskz_loadu_ps(mask0, b);
    const __m512 b1 = V == 2 ? _mm512_maskz_loadu_ps(mask1, b + 16) : b0;
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      const __m512 av = _mm512_set1_ps(a_rows[r][a_offset]);
      acc[r][0] = _mm512_fmadd_ps(av, b0, acc[r][0]);
      if constexpr (V == 2) acc[r][1] = _mm512_fmadd_ps(av, b1, acc[r][1]);
    }
    a_offset += a_col;
    b += ldb;
  }
#pragma GCC unroll 8
  for (int r = 0; r < R; ++r) {
    float* c = g.c + static_cast<int64_t>(row0 + r) * g.ldc + col0;
    _mm512_mask_storeu_ps(c, mask0, Finish<E>(acc[r][0], g, row0 + r, col0, mask0));
    if constexpr (V == 2) _mm512_mask_storeu_ps(c + 16, mask1, Finish<E>(acc[r][V - 1], g, row0 + r, col0 + 16, mask1));
  }
}

template <int V, GemmEpilogue E>
void RowTail(const GemmArgs& g, int row0, int rows, int col0) {
  switch (rows) {
    case 1: return MicroKernel<1, V, E>(g, row0, col0);
    case 2: return MicroKernel<2, V, E>(g, row0, col0);
    case 3: return MicroKernel<3, V, E>(g, row0, col0);
    case 4: return MicroKernel<4, V, E>(g, row0, col0);
    case 5: return MicroKernel<5, V, E>(g, row0, col0);
    case 6: return MicroKernel<6, V, E>(g, row0, col0);
    case 7: return MicroKernel<7, V, E>(g, row0, col0);
    default: return;
  }
}

// One output column (the critic's Q head): a dot product per row, vectorised along k. Needs a_col == 1.
template <GemmEpilogue E>
void SingleColumn(const GemmArgs& g) {
  for (int i = 0; i < g.m; ++i) {
    const float* a = g.a + static_cast<int64_t>(i) * g.a_row;
    // Four independent accumulators hide the FMA latency of this single dependency chain.
    __m512 acc0 = _mm512_setzero_ps(), acc1 = _mm512_setzero_ps(), acc2 = _mm512_setzero_ps(),
           acc3 = _mm512_setzero_ps();
    int kk = 0;
    for (; kk + 64 <= g.k; kk += 64) {
      acc0 = _mm512_fmadd_ps(_mm512_loadu_ps(a + kk), _mm512_loadu_ps(g.b + kk), acc0);
      acc1 = _mm512_fmadd_ps(_mm512_loadu_ps(a + kk + 16), _mm512_loadu_ps(g.b + kk + 16), acc1);
      acc2 = _mm512_fmadd_ps(_mm512_loadu_ps(a + kk + 32), _mm512_loadu_ps(g.b + kk + 32), acc2);
      acc3 = _mm512_fmadd_ps(_mm512_loadu_ps(a + kk + 48), _mm512_loadu_ps(g.b + kk + 48), acc3);
    }
    for (; kk + 16 <= g.k; kk += 16) {
      acc0 = _mm512_fmadd_ps(_mm512_loadu_ps(a + kk), _mm512_loadu_ps(g.b + kk), acc0);
    }
    const __mmask16 tail = TailMask(g.k - kk);
    acc1 = _mm512_fmadd_ps(_mm512_maskz_loadu_ps(tail, a + kk), _mm512_maskz_loadu_ps(tail, g.b + kk), acc1);
    const __m512 acc = _mm512_add_ps(_mm512_add_ps(acc0, acc1), _mm512_add_ps(acc2, acc3));
    float sum = _mm512_reduce_add_ps(acc);
    if constexpr (E == GemmEpilogue::kBias || E == GemmEpilogue::kBiasRelu) sum += g.bias[0];
    if constexpr (E == GemmEpilogue::kBiasRelu) sum = std::max(sum, 0.0f);
    if constexpr (E == GemmEpilogue::kMaskPositive) sum = g.mask[static_cast<int64_t>(i) * g.ldmask] > 0 ? sum : 0;
    g.c[static_cast<int64_t>(i) * g.ldc] = sum;
  }
}

template <GemmEpilogue E>
void GemmWith(const GemmArgs& g) {
  if (g.n == 1 && g.a_col == 1 && g.ldb == 1) return SingleColumn<E>(g);
  // Column panels of 32 (the B panel, k x 32 floats, stays in L1 while all row blocks pass over it).
  for (int col0 = 0; col0 < g.n; col0 += 32) {
    const bool wide = g.n - col0 > 16;
    int row0 = 0;
    for (; row0 + kRows <= g.m; row0 += kRows) {
      if (wide) {
        MicroKernel<kRows, 2, E>(g, row0, col0);
      } else {
        MicroKernel<kRows, 1, E>(g, row0, col0);
      }
    }
    if (row0 < g.m) {
      if (wide) {
        RowTail<2, E>(g, row0, g.m - row0, col0);
      } else {
        RowTail<1, E>(g, row0, g.m - row0, col0);
      }
    }
  }
}

}  // namespace

bool HasFastGemm() { return true; }

void Gemm(const GemmArgs& g) {
  switch (g.epilogue) {
    case GemmEpilogue::kStore: return GemmWith<GemmEpilogue::kStore>(g);
    case GemmEpilogue::kBias: return GemmWith<GemmEpilogue::kBias>(g);
    case GemmEpilogue::kBiasRelu: return GemmWith<GemmEpilogue::kBiasRelu>(g);
    case GemmEpilogue::kMaskPositive: return GemmWith<GemmEpilogue::kMaskPositive>(g);
  }
}

#else

bool HasFastGemm() { return false; }
void Gemm(const GemmArgs&) {}

#endif

namespace {

#if defined(__AVX512F__)
// dst (16 x 16, ld_dst) = src (16 x 16, ld_src)^T in registers: 4 rounds of interleaves.
void Transpose16x16(const float* src, int64_t ld_src, float* dst, int64_t ld_dst) {
  __m512 r[16], t[16];
  for (int i = 0; i < 16; ++i) r[i] = _mm512_loadu_ps(src + i * ld_src);
  for (int i = 0; i < 16; i += 2) {
    t[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);
    t[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 16; i += 4) {
    r[i] = _mm512_shuffle_ps(t[i], t[i + 2], 0x44);
    r[i + 1] = _mm512_shuffle_ps(t[i], t[i + 2], 0xEE);
    r[i + 2] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0x44);
    r[i + 3] = _mm512_shuffle_ps(t[i + 1], t[i + 3], 0xEE);
  }
  for (int i = 0; i < 4; ++i) {
    t[i] = _mm512_shuffle_f32x4(r[i], r[i + 4], 0x88);
    t[i + 4] = _mm512_shuffle_f32x4(r[i], r[i + 4], 0xDD);
    t[i + 8] = _mm512_shuffle_f32x4(r[i + 8], r[i + 12], 0x88);
    t[i + 12] = _mm512_shuffle_f32x4(r[i + 8], r[i + 12], 0xDD);
  }
  for (int i = 0; i < 4; ++i) {
    r[i] = _mm512_shuffle_f32x4(t[i], t[i + 8], 0x88);
    r[i + 8] = _mm512_shuffle_f32x4(t[i], t[i + 8], 0xDD);
    r[i + 4] = _mm512_shuffle_f32x4(t[i + 4], t[i + 12], 0x88);
    r[i + 12] = _mm512_shuffle_f32x4(t[i + 4], t[i + 12], 0xDD);
  }
  // r[j] now holds column j of the source.
  for (int j = 0; j < 16; ++j) _mm512_storeu_ps(dst + j * ld_dst, r[j]);
}
#endif

void TransposeScalar(const float* src, int r0, int r1, int c0, int c1, int64_t ld_src, float* dst, int64_t ld_dst) {
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; ++c) dst[static_cast<int64_t>(c) * ld_dst + r] = src[static_cast<int64_t>(r) * ld_src + c];
  }
}

}  // namespace

void Transpose(const float* src, int rows, int cols, int64_t ld_src, float* dst, int64_t ld_dst) {
  constexpr int kTile = 16;
  for (int r0 = 0; r0 < rows; r0 += kTile) {
    for (int c0 = 0; c0 < cols; c0 += kTile) {
      const int r1 = std::min(rows, r0 + kTile), c1 = std::min(cols, c0 + kTile);
#if defined(__AVX512F__)
      if (r1 - r0 == kTile && c1 - c0 == kTile) {
        Transpose16x16(src + static_cast<int64_t>(r0) * ld_src + c0, ld_src, dst + static_cast<int64_t>(c0) * ld_dst + r0,
                       ld_dst);
        continue;
      }
#endif
      TransposeScalar(src, r0, r1, c0, c1, ld_src, dst, ld_dst);
    }
  }
}

}  // namespace lcerl::nn
