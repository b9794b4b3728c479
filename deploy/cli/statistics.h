// The statistics a report of many seeds gives (docs/results-format.md): median, the interquartile mean (IQM) and its
// stratified bootstrap confidence interval (Agarwal et al., "Deep RL at the edge of the statistical precipice",
// NeurIPS 2021, and their library rliable), and two properties of a learning curve: how often it collapsed and the
// area under it. Pure functions of their inputs (the bootstrap's draws come from its seed); thread-safe.
#pragma once

#include <cstdint>
#include <vector>

namespace lcerl::stats {

// NaN for an empty sample.
double Mean(const std::vector<double>& v);
double Median(const std::vector<double>& v);
// Sample standard deviation (n - 1); NaN below two values.
double SampleStd(const std::vector<double>& v);

// The mean of the middle half: sorted, floor(n / 4) values cut from each end (scipy.stats.trim_mean(v, 0.25), as
// rliable's IQM). NaN for an empty sample.
double InterquartileMean(const std::vector<double>& v);

struct Interval {
  double low = 0, high = 0;
};

// Percentile confidence interval of the IQM of the pooled sample, by the stratified bootstrap: each replicate
// resamples every stratum (a task's seeds, say) with replacement to its own size, pools them and takes the IQM;
// the interval is the (1 - confidence) / 2 and (1 + confidence) / 2 quantiles of the replicates (linear
// interpolation between order statistics, numpy's default). Replicates draw from Rng::Stream(seed, "bootstrap").
// An empty stratum is skipped; NaN bounds if every stratum is empty.
Interval IqmBootstrapCi(const std::vector<std::vector<double>>& strata, int replicates, double confidence,
                        uint64_t seed);

// The q-quantile (0 <= q <= 1) of v by linear interpolation between order statistics; NaN if v is empty.
double Quantile(std::vector<double> v, double q);

// How many evaluations at or after from_step fell below half of the best evaluation before them (over the whole
// curve so far, from step 0), counted only while that best is positive. steps and returns are the curve's rows
// in order, of equal length.
int CollapseCount(const std::vector<int64_t>& steps, const std::vector<double>& returns, int64_t from_step);

// The area under the learning curve as the mean return over all its evaluations (evaluations are equally spaced
// in counted steps, so this is the curve's average height); NaN for an empty curve.
double AreaUnderCurve(const std::vector<double>& returns);

}  // namespace lcerl::stats
