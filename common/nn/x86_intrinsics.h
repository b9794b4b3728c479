// <immintrin.h> for the code that inlines AVX-512 kernels (gemm.cc's, Eigen's in mlp.cc), with one GCC 12 bug kept
// out of the build log: its avx512fintrin.h makes the pass-through operand of unmasked intrinsics undefined on
// purpose (`__m512 __Y = __Y;`) and then warns about that line wherever they are inlined (GCC bug 105593, fixed in
// GCC 13 by the same pragmas inside the header). The pragmas cover the lines of GCC's headers only, and only if
// this is where they are first included: include it before any other header of the file (Eigen's included), so
// that the project's own code keeps every warning.
#pragma once

#if defined(__GNUC__) && !defined(__clang__)  // clang (deploy/fuzz.sh) has neither the bug nor the warning group
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif
