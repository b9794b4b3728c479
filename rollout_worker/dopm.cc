#include "rollout_worker/dopm.h"

#include <algorithm>
#include <cmath>

#include "common/nn/flat_params.h"
#include "common/nn/mlp.h"

namespace lcerl::rollout_worker {
namespace {

// d = x / y on the weights of every layer (biases stay 0), x ~ N(0, sigma^2) in flat order (eq. 2).
std::vector<float> DrawPerturbation(const nn::MlpShape& shape, const std::vector<float>& sensitivity, double sigma,
                                    Rng& rng) {
  std::vector<float> d(sensitivity.size(), 0.0f);
  const std::vector<nn::LayerOffsets> offsets = nn::ComputeLayerOffsets(shape);
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int64_t count = static_cast<int64_t>(shape.sizes[l]) * shape.sizes[l + 1];
    for (int64_t k = offsets[l].weight; k < offsets[l].weight + count; ++k) {
      d[k] = static_cast<float>(rng.Normal(0.0, sigma) / sensitivity[k]);
    }
  }
  return d;
}

std::vector<float> AddScaled(const std::vector<float>& theta, const std::vector<float>& d, double scale) {
  std::vector<float> out(theta.size());
  for (size_t k = 0; k < theta.size(); ++k) out[k] = static_cast<float>(theta[k] + scale * d[k]);
  return out;
}

}  // namespace

std::vector<float> Sensitivity(const nn::MlpShape& shape, const float* params, const float* states, int num_states) {
  const int64_t count = nn::ParamCount(shape);
  std::vector<double> sum_sq(count, 0.0);
  if (num_states > 0) {
    const int act_dim = shape.output_dim();
    nn::Mlp<float> mlp(shape, num_states);
    std::vector<float> d_output(static_cast<size_t>(num_states) * act_dim);
    std::vector<float> grad(count);
    for (int p = 0; p < act_dim; ++p) {
      mlp.Forward(params, states, num_states, shape.input_dim());
      for (int q = 0; q < num_states; ++q) {
        for (int a = 0; a < act_dim; ++a) d_output[static_cast<size_t>(q) * act_dim + a] = a == p ? 1.0f : 0.0f;
      }
      // d_output = 1 on column p of every row: grad = sum_q d pi(s_q)_p / d theta.
      mlp.Backward(params, d_output.data(), grad.data());
      for (int64_t k = 0; k < count; ++k) sum_sq[k] += static_cast<double>(grad[k]) * grad[k];
    }
  }
  std::vector<float> y(count);
  for (int64_t k = 0; k < count; ++k) {
    float v = static_cast<float>(std::sqrt(sum_sq[k]));
    if (v == 0.0f) v = 1.0f;  // PDERL: scaling[scaling == 0] = 1.0
    if (v < 0.01f) v = 0.01f; // PDERL: scaling[scaling < 0.01] = 0.01
    y[k] = v;
  }
  return y;
}

const char* MutationWinnerName(MutationWinner winner) {
  switch (winner) {
    case MutationWinner::kPlus: return "plus";
    case MutationWinner::kMinus: return "minus";
    case MutationWinner::kSecondPlus: return "second_plus";
    case MutationWinner::kSecondMinus: return "second_minus";
  }
  return "?";
}

MutationResult ProximalMutate(const nn::MlpShape& shape, const std::vector<float>& parent,
                              const std::vector<float>& sensitivity, double f_before, const MutationOptions& options,
                              Rng& rng, const FitnessFn& fitness) {
  MutationResult result;
  bool have_best = false;
  auto consider = [&](std::vector<float> candidate, double f, MutationWinner label) {
    if (!have_best || f > result.fitness) {
      result.params = std::move(candidate);
      result.fitness = f;
      result.winner = label;
      have_best = true;
    }
  };

  double sigma = options.sigma;
  const int max_rounds = options.mutation == config::DOPM ? 2 : 1;
  for (int round = 0; round < max_rounds; ++round) {
    const bool second = round == 1;
    const std::vector<float> d = DrawPerturbation(shape, sensitivity, sigma, rng);
    MutationRound log;
    log.sigma = sigma;
    std::vector<float> plus = AddScaled(parent, d, 1.0);
    log.f_plus = fitness(plus);
    consider(std::move(plus), log.f_plus, second ? MutationWinner::kSecondPlus : MutationWinner::kPlus);
    if (options.mutation == config::PROXIMAL) {
      result.rounds.push_back(log);
      break;
    }
    // eq. 5; alpha = 1 when f_before is (numerically) zero, where the ratio is undefined.
    log.alpha = std::fabs(f_before) < 1e-8 ? 1.0 : std::fabs(log.f_plus / f_before);
    std::vector<float> minus = AddScaled(parent, d, -log.alpha);  // eq. 4
    log.f_minus = fitness(minus);
    consider(std::move(minus), log.f_minus, second ? MutationWinner::kSecondMinus : MutationWinner::kMinus);
    result.rounds.push_back(log);
    if (std::max(log.f_plus, log.f_minus) > f_before) break;  // success: no secondary mutation
    sigma *= options.secondary_sigma_factor;                  // eq. 6
  }
  return result;
}

}  // namespace lcerl::rollout_worker
