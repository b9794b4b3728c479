#include "deploy/cli/rank_sum.h"

#include <algorithm>
#include <cmath>

namespace lcerl {
namespace {

// Below this size per sample the exact distribution is cheap (at most 99 values, rank sums up to 4950) and the
// normal approximation visibly off in the tails, which is where significance is decided.
constexpr int kExactLimit = 50;

// The null distribution of U for samples of n1 and n2 without ties: P(U = u) for u = 0 .. n1 n2, the share of
// the C(n1 + n2, n1) equally likely rank subsets of size n1 whose rank sum is u + n1 (n1 + 1) / 2. Counted as
// subset sums of ranks 1..N in doubles (C(98, 49) ~ 2.5e28 fits; only ratios are needed).
std::vector<double> ExactUDistribution(int n1, int n2) {
  const int n = n1 + n2;
  const int max_sum = n * (n + 1) / 2;
  // ways[k][s]: subsets of size k of the ranks seen so far with sum s.
  std::vector<std::vector<double>> ways(n1 + 1, std::vector<double>(max_sum + 1, 0.0));
  ways[0][0] = 1;
  for (int rank = 1; rank <= n; ++rank)
    for (int k = std::min(rank, n1); k >= 1; --k)
      for (int s = max_sum; s >= rank; --s) ways[k][s] += ways[k - 1][s - rank];
  const int min_sum = n1 * (n1 + 1) / 2;
  std::vector<double> p(static_cast<size_t>(n1) * n2 + 1);
  double total = 0;
  for (size_t u = 0; u < p.size(); ++u) total += p[u] = ways[n1][min_sum + u];
  for (double& v : p) v /= total;
  return p;
}

}  // namespace

StatusOr<RankSumResult> RankSumTest(const std::vector<double>& first, const std::vector<double>& second) {
  if (first.empty() || second.empty()) return Status::InvalidArgument("rank-sum test: both samples need values");
  for (const auto* sample : {&first, &second})
    for (double v : *sample)
      if (!std::isfinite(v)) return Status::InvalidArgument("rank-sum test: non-finite value in a sample");

  RankSumResult r;
  r.n1 = static_cast<int>(first.size());
  r.n2 = static_cast<int>(second.size());
  const int n = r.n1 + r.n2;
  std::vector<std::pair<double, int>> pooled;  // (value, 0 = first sample, 1 = second)
  for (double v : first) pooled.push_back({v, 0});
  for (double v : second) pooled.push_back({v, 1});
  std::sort(pooled.begin(), pooled.end());

  double tie_term = 0;  // sum over tie groups of t^3 - t
  for (int i = 0; i < n;) {
    int j = i;
    while (j < n && pooled[j].first == pooled[i].first) ++j;
    const double mid_rank = (i + 1 + j) / 2.0;  // ranks i+1 .. j share their mean
    for (int k = i; k < j; ++k)
      if (pooled[k].second == 0) r.rank_sum += mid_rank;
    const double t = j - i;
    tie_term += t * t * t - t;
    i = j;
  }
  r.u = r.rank_sum - r.n1 * (r.n1 + 1) / 2.0;

  const double mean = r.n1 * static_cast<double>(r.n2) / 2.0;
  const double variance = r.n1 * static_cast<double>(r.n2) / 12.0 * ((n + 1) - tie_term / (n * (n - 1.0)));
  const double deviation = r.u - mean;
  if (variance > 0) {
    const double corrected = deviation - std::copysign(std::min(0.5, std::fabs(deviation)), deviation);
    r.z = corrected / std::sqrt(variance);
  }

  r.exact = tie_term == 0 && r.n1 < kExactLimit && r.n2 < kExactLimit;
  if (r.exact) {
    const std::vector<double> p = ExactUDistribution(r.n1, r.n2);
    const size_t u = static_cast<size_t>(std::llround(r.u));  // integral without ties
    double lower = 0, upper = 0;
    for (size_t k = 0; k < p.size(); ++k) (k <= u ? lower : upper) += p[k];
    upper += p[u];  // P(U >= u) includes u itself
    r.p_value = std::min(1.0, 2 * std::min(lower, upper));
  } else {
    r.p_value = variance > 0 ? std::min(1.0, std::erfc(std::fabs(r.z) / std::sqrt(2.0))) : 1.0;
  }
  return r;
}

}  // namespace lcerl
