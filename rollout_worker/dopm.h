// Proximal mutations of an actor: the double opposite proximal mutation (DOPM, paper III-C, eqs. 2-6) and, as the
// ablation, PDERL's plain proximal mutation (one theta + d round, paper Fig. 7). Only the weight matrices are
// mutated, never biases (PDERL). Fitness evaluations are the caller's FitnessFn (on a worker: noise-free episodes;
// in tests: a stub), so the operator is a pure function of (params, states, f_before, rng, fitness).
// Thread safety: none needed; no shared state.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"

namespace lcerl::rollout_worker {

// PDERL's sensitivity (paper eq. 3): y_k = sqrt(sum_p (sum_q d pi(s_q)_p / d theta_k)^2) over the num_states
// states (num_states x input_dim, row-major) and every action dimension p of the max_action * tanh output, one
// backward pass per p; then y = 0 -> 1 and y < 0.01 -> 0.01. Returns ParamCount(shape) values (biases included,
// though DOPM does not use theirs).
std::vector<float> Sensitivity(const nn::MlpShape& shape, const float* params, const float* states, int num_states);

// Fitness of a candidate parameter vector (higher is better).
using FitnessFn = std::function<double(const std::vector<float>& params)>;

struct MutationOptions {
  config::MutationOperator mutation = config::DOPM;
  double sigma = 0.01;                 // std of x (Table II)
  double secondary_sigma_factor = 1.5; // eq. 6, for the single secondary round
};

enum class MutationWinner { kPlus, kMinus, kSecondPlus, kSecondMinus };
const char* MutationWinnerName(MutationWinner winner);  // "plus", "minus", "second_plus", "second_minus"

struct MutationRound {
  double sigma = 0;
  double alpha = 0;    // eq. 5; 0 for the proximal ablation (no opposite candidate)
  double f_plus = 0;   // fitness of theta + d
  double f_minus = 0;  // fitness of theta - alpha d; 0 for the proximal ablation
};

struct MutationResult {
  std::vector<float> params;  // the adopted candidate
  double fitness = 0;         // its evaluation: the child's f_i
  MutationWinner winner = MutationWinner::kPlus;
  std::vector<MutationRound> rounds;  // 1 or 2
};

// One child from parent (ParamCount(shape) values) with the given sensitivity. DOPM: round at sigma (x ~ N(0,
// sigma^2) per weight, d = x / y, theta+ = theta + d, alpha = |f+ / f_before| or 1 if |f_before| < 1e-8,
// theta- = theta - alpha d); if max(f+, f-) <= f_before one more round at secondary_sigma_factor * sigma with fresh
// x; the best of all candidates is adopted (first evaluated wins ties). x is drawn weight by weight in flat order.
MutationResult ProximalMutate(const nn::MlpShape& shape, const std::vector<float>& parent,
                              const std::vector<float>& sensitivity, double f_before, const MutationOptions& options,
                              Rng& rng, const FitnessFn& fitness);

}  // namespace lcerl::rollout_worker
