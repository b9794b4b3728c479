#include "deploy/cli/statistics.h"

#include <algorithm>
#include <cmath>

#include "common/rng/rng.h"

namespace lcerl::stats {

double Mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double Median(const std::vector<double>& v) { return Quantile(v, 0.5); }

double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = Mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double position = q * static_cast<double>(v.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, v.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return v[below] + fraction * (v[above] - v[below]);
}

namespace {

// IQM of v, which it sorts.
double SortedIqm(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  const size_t cut = v.size() / 4;
  double sum = 0;
  for (size_t i = cut; i < v.size() - cut; ++i) sum += v[i];
  return sum / static_cast<double>(v.size() - 2 * cut);
}

}  // namespace

double InterquartileMean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  std::vector<double> sorted = v;
  return SortedIqm(sorted);
}

Interval IqmBootstrapCi(const std::vector<std::vector<double>>& strata, int replicates, double confidence,
                        uint64_t seed) {
  size_t pooled_size = 0;
  for (const std::vector<double>& s : strata) pooled_size += s.size();
  if (pooled_size == 0 || replicates < 1) return {NAN, NAN};
  Rng rng = Rng::Stream(seed, "bootstrap");
  std::vector<double> pooled(pooled_size), iqms(static_cast<size_t>(replicates));
  for (double& iqm : iqms) {
    size_t k = 0;
    for (const std::vector<double>& s : strata)
      for (size_t i = 0; i < s.size(); ++i) pooled[k++] = s[rng.Below(s.size())];
    iqm = SortedIqm(pooled);
  }
  const double tail = (1 - confidence) / 2;
  return {Quantile(iqms, tail), Quantile(iqms, 1 - tail)};
}

int CollapseCount(const std::vector<int64_t>& steps, const std::vector<double>& returns, int64_t from_step) {
  int collapses = 0;
  double best = -INFINITY;
  for (size_t i = 0; i < returns.size() && i < steps.size(); ++i) {
    if (steps[i] >= from_step && best > 0 && returns[i] < 0.5 * best) ++collapses;
    if (returns[i] > best) best = returns[i];
  }
  return collapses;
}

double AreaUnderCurve(const std::vector<double>& returns) { return Mean(returns); }

}  // namespace lcerl::stats
