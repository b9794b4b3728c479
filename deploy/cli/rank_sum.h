// The two-sided Wilcoxon rank-sum test (equivalently Mann-Whitney U) between two independent samples, as used in
// the LCERL paper's Table IV to compare algorithms over seeds. Ties get mid-ranks. The p-value is exact (the
// permutation distribution of U, counted) when there are no ties and both samples have fewer than 50 values;
// otherwise it is the normal approximation with the tie-corrected variance and a continuity correction of 1/2
// (R's wilcox.test defaults). Pure function; safe to call from any thread.
#pragma once

#include <vector>

#include "common/util/status.h"

namespace lcerl {

struct RankSumResult {
  int n1 = 0, n2 = 0;
  double rank_sum = 0;  // W: the sum of the first sample's ranks in the pooled sample
  double u = 0;         // U of the first sample: W - n1 (n1 + 1) / 2; 0 .. n1 n2, large = first sample larger
  double z = 0;         // the normal approximation's statistic (computed either way; < 0: first sample smaller)
  double p_value = 1;   // two-sided
  bool exact = false;   // which of the two p-values this is
};

// InvalidArgument if a sample is empty or holds a non-finite value.
StatusOr<RankSumResult> RankSumTest(const std::vector<double>& first, const std::vector<double>& second);

}  // namespace lcerl
