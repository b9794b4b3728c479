// ERL's genetic operators (Khadka & Tumer 2018) as their public code applies them (docs/baselines.md "ERL"), on
// flat actor parameters (common/nn/flat_params.h). "Row o" of a layer is W[o][*], the weights into output neuron o
// (PyTorch's weight[o, :]): their code copies whole rows. Pure functions of (parameters, rng): the same stream gives
// the same children on any host. Thread safety: none needed; no shared state.
#pragma once

#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"

namespace lcerl::coordinator {

// Their mutate_inplace's constants, as defaults.
struct ErlMutationOptions {
  double strength = 0.1;             // a normal mutation: w += N(0, (strength * w)^2)
  double fraction = 0.1;             // a mutated matrix of n weights gets U{0 .. ceil(fraction * n) - 1} draws
  double super_probability = 0.05;   // a draw is a super mutation: w += N(0, (super_strength * w)^2)
  double super_strength = 10;
  double reset_probability = 0.05;   // ... or a reset: w = N(0, 1); else a normal mutation
  double weight_limit = 1e6;         // |w| after each draw
};

// What one ErlMutate did (records and tests).
struct ErlMutationCounts {
  int matrices = 0;  // weight matrices chosen
  int normal = 0, super = 0, reset = 0;
};

// Mutates weight matrices only, never biases. Per layer in order: u ~ U[0,1), and the matrix is chosen if
// U[0,1) < 2u (probability 3/4 on average); a chosen matrix of n weights gets k ~ U{0 .. ceil(fraction * n) - 1}
// draws, each at output o ~ U{0..out-1}, input i ~ U{0..in-1} (a position may be drawn twice), kind by
// v ~ U[0,1): v < super_probability super, v < super + reset probability reset, else normal; then clamped.
ErlMutationCounts ErlMutate(const nn::MlpShape& shape, const ErlMutationOptions& options, Rng& rng,
                            std::vector<float>* params);

// Crosses a and b in place (their crossover_inplace). Per layer in order, the weights: k ~ U{0 .. 2 out - 1}
// copies, each r ~ U[0,1), o ~ U{0..out-1}: r < 0.5 copies b's row o into a, else a's row o into b; then the
// biases: k ~ U{0 .. out - 1} copies of single entries the same way. Copies, not swaps, applied in order.
void ErlCrossover(const nn::MlpShape& shape, Rng& rng, std::vector<float>* a, std::vector<float>* b);

}  // namespace lcerl::coordinator
