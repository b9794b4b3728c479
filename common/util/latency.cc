#include "common/util/latency.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace lcerl {

int64_t RealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double MillisecondsSince(int64_t publish_time_ns) {
  if (publish_time_ns <= 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(RealtimeNs() - publish_time_ns) * 1e-6;
}

void LatencyHistogram::Add(double ms) {
  if (!(ms >= 0)) ms = 0;  // NaN and clock steps backwards count as 0
  // Bucket b holds (lowest * 10^((b-1)/10), lowest * 10^(b/10)]; bucket 0 everything up to 1 us.
  int bucket = ms <= kLowestMs ? 0 : static_cast<int>(std::ceil(kPerDecade * std::log10(ms / kLowestMs)));
  bucket = std::clamp(bucket, 0, kBuckets - 1);
  ++buckets_[bucket];
  ++count_;
  sum_ += ms;
  max_ = std::max(max_, ms);
}

double LatencyHistogram::Percentile(double p) const {
  if (count_ == 0) return 0;
  const int64_t rank = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * count_)));
  int64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[b];
    if (seen < rank) continue;
    if (b == kBuckets - 1) return max_;  // the overflow bucket has no upper edge
    return std::min(max_, kLowestMs * std::pow(10.0, static_cast<double>(b) / kPerDecade));
  }
  return max_;
}

}  // namespace lcerl
