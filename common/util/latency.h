// Latency figures measured inside a run: the wall clock that DDS samples carry (publish_time_ns) and a fixed-size
// histogram that a hot path can feed without allocating. One host, one clock: a latency across hosts also
// contains their clock offset.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace lcerl {

// CLOCK_REALTIME in nanoseconds: the stamp writers put in publish_time_ns.
int64_t RealtimeNs();

// Milliseconds from a publish_time_ns stamp to now; negative stamps (unset: 0) give NaN.
double MillisecondsSince(int64_t publish_time_ns);

// A histogram of latencies in milliseconds over 10 logarithmic buckets per decade from 1 us to 100 s; a
// percentile is the upper edge of the bucket that holds it (at most 26 % above the true value). Plain value,
// no allocation; not thread-safe.
class LatencyHistogram {
 public:
  void Add(double ms);
  int64_t count() const { return count_; }
  double max_ms() const { return max_; }
  double mean_ms() const { return count_ > 0 ? sum_ / static_cast<double>(count_) : 0.0; }
  // p in [0, 1]; 0 when empty.
  double Percentile(double p) const;

 private:
  static constexpr int kDecades = 8, kPerDecade = 10, kBuckets = kDecades * kPerDecade + 1;
  static constexpr double kLowestMs = 1e-3;
  std::array<int64_t, kBuckets> buckets_{};
  int64_t count_ = 0;
  double sum_ = 0, max_ = 0;
};

}  // namespace lcerl
