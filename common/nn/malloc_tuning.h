// Call TuneMallocForTraining() once at start-up of every process that trains (learner, trainer, bench, tests).
// Why: Eigen allocates ~256 KB of GEMM packing buffers per product, above glibc's 128 KB default mmap threshold,
// so every product would mmap + fault + munmap (perf-notes.md trap 1: 30-40 GFLOP/s instead of 150).
#pragma once

namespace lcerl::nn {

// Raises the mmap threshold to 64 MiB and the trim threshold to 128 MiB. Idempotent; call before other threads.
void TuneMallocForTraining();

}  // namespace lcerl::nn
