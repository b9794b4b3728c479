// SepCem: CEM-RL's cross-entropy method over actor parameters (Pourchot & Sigaud 2019; their public code's sepCEM,
// docs/baselines.md "CEM-RL"): a Gaussian with a diagonal covariance, sampled antithetically, its mean and variance
// refitted to the best half of each population. Plain values in and out; the driver trains half of the samples with
// TD3 before they are evaluated and hands the trained parameters to Tell (their code is Lamarckian).
// Not thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "common/rng/rng.h"
#include "common/util/status.h"

namespace lcerl::coordinator {

struct CemOptions {
  int population = 10;            // [P]
  int parents = 5;                // [P] the elites the mean is refitted to (their code: population / 2)
  double initial_variance = 1e-3; // [P] "sigma_init", a variance in their code
  double damping = 1e-3;          // [P] added to every variance, decaying towards damping_limit
  double damping_limit = 1e-5;    // [P]
  double damping_decay = 0.95;    // [P] damping <- decay * damping + (1 - decay) * limit, at each Tell
  // [C] their code divides the weighted squared deviations by the parents once more (the weights already sum to 1;
  // the paper's formula has no such factor). true: as their code.
  bool divide_variance_by_parents = true;
};

// InvalidArgument naming the field unless population >= 2 and even (antithetic pairs), 1 <= parents <= population,
// the variance and dampings are positive and finite, and 0 <= decay < 1.
Status CheckCemOptions(const CemOptions& options);

class SepCem {
 public:
  // mean: the initial actor's parameters. options must pass CheckCemOptions.
  SepCem(const std::vector<float>& mean, const CemOptions& options);

  // population samples: eps_k ~ N(0, I) for k < population / 2, drawn sample by sample in parameter order, and
  // x_k = mean + eps_k sqrt(variance), x_{k + population/2} = mean - eps_k sqrt(variance).
  std::vector<std::vector<float>> Ask(Rng& rng) const;
  // solutions (population of them, as evaluated: trained ones included) and their fitness (finite): sorted by
  // fitness, best first (ties: the earlier); damping decays; w_i = log((parents + 1) / i) / sum, i = 1..parents;
  // new mean = sum_i w_i x_(i); variance = sum_i w_i (x_(i) - old mean)^2 [/ parents] + damping.
  void Tell(const std::vector<std::vector<float>>& solutions, const std::vector<double>& fitness);

  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& variance() const { return variance_; }
  double damping() const { return damping_; }
  // The elites' weights, best first.
  const std::vector<double>& weights() const { return weights_; }
  std::vector<float> MeanParams() const;

  // The distribution back from a checkpoint: InvalidArgument naming what does not fit unless mean and variance
  // have the same size, every value is finite, every variance and the damping positive; nothing changes then.
  Status Restore(std::vector<double> mean, std::vector<double> variance, double damping);

 private:
  CemOptions options_;
  std::vector<double> mean_, variance_, weights_;
  double damping_;
};

}  // namespace lcerl::coordinator
