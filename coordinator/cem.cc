#include "coordinator/cem.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "common/util/text.h"

namespace lcerl::coordinator {

Status CheckCemOptions(const CemOptions& o) {
  auto bad = [](const std::string& field, const std::string& rule, double value) {
    return Status::InvalidArgument("CEM " + field + " must be " + rule + ", got " + std::to_string(value));
  };
  if (o.population < 2 || o.population % 2 != 0) return bad("population", "even and >= 2", o.population);
  if (o.parents < 1 || o.parents > o.population) return bad("parents", "in [1, population]", o.parents);
  if (!(o.initial_variance > 0) || !std::isfinite(o.initial_variance))
    return bad("initial_variance", "positive and finite", o.initial_variance);
  if (!(o.damping > 0) || !std::isfinite(o.damping)) return bad("damping", "positive and finite", o.damping);
  if (!(o.damping_limit > 0) || !std::isfinite(o.damping_limit))
    return bad("damping_limit", "positive and finite", o.damping_limit);
  if (!(o.damping_decay >= 0 && o.damping_decay < 1)) return bad("damping_decay", "in [0, 1)", o.damping_decay);
  return Status::OK();
}

SepCem::SepCem(const std::vector<float>& mean, const CemOptions& options)
    : options_(options), mean_(mean.begin(), mean.end()), variance_(mean.size(), options.initial_variance),
      damping_(options.damping) {
  for (int i = 1; i <= options.parents; ++i) weights_.push_back(std::log((options.parents + 1.0) / i));
  const double sum = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  for (double& w : weights_) w /= sum;
}

std::vector<std::vector<float>> SepCem::Ask(Rng& rng) const {
  const size_t n = mean_.size();
  const int half = options_.population / 2;
  std::vector<std::vector<float>> samples(options_.population, std::vector<float>(n));
  for (int k = 0; k < half; ++k) {
    for (size_t i = 0; i < n; ++i) {
      const double step = rng.Normal() * std::sqrt(variance_[i]);
      samples[k][i] = static_cast<float>(mean_[i] + step);
      samples[k + half][i] = static_cast<float>(mean_[i] - step);
    }
  }
  return samples;
}

void SepCem::Tell(const std::vector<std::vector<float>>& solutions, const std::vector<double>& fitness) {
  std::vector<size_t> order(solutions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return fitness[a] > fitness[b]; });
  damping_ = options_.damping_decay * damping_ + (1 - options_.damping_decay) * options_.damping_limit;
  const std::vector<double> old_mean = mean_;
  const double scale = options_.divide_variance_by_parents ? 1.0 / options_.parents : 1.0;
  for (size_t i = 0; i < mean_.size(); ++i) {
    double m = 0, v = 0;
    for (int e = 0; e < options_.parents; ++e) {
      const double x = solutions[order[e]][i];
      m += weights_[e] * x;
      v += weights_[e] * (x - old_mean[i]) * (x - old_mean[i]);
    }
    mean_[i] = m;
    variance_[i] = scale * v + damping_;
  }
}

std::vector<float> SepCem::MeanParams() const { return std::vector<float>(mean_.begin(), mean_.end()); }

Status SepCem::Restore(std::vector<double> mean, std::vector<double> variance, double damping) {
  if (mean.size() != variance.size())
    return Status::InvalidArgument("CEM state: " + std::to_string(mean.size()) + " means and " +
                                   std::to_string(variance.size()) + " variances");
  for (size_t i = 0; i < mean.size(); ++i) {
    if (!std::isfinite(mean[i]))
      return Status::InvalidArgument("CEM state: mean " + std::to_string(i) + " is " + NumberText(mean[i]));
    if (!(std::isfinite(variance[i]) && variance[i] > 0))
      return Status::InvalidArgument("CEM state: variance " + std::to_string(i) + " is " + NumberText(variance[i]));
  }
  if (!(std::isfinite(damping) && damping > 0))
    return Status::InvalidArgument("CEM state: damping " + NumberText(damping));
  mean_ = std::move(mean);
  variance_ = std::move(variance);
  damping_ = damping;
  return Status::OK();
}

}  // namespace lcerl::coordinator
