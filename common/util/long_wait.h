// LongWait: a wait that lasts says so. A silent wait for a peer that never comes (a writer that never matched,
// a batch that never arrived) looks like a hang; this logs, every `period` of waiting, how long it has been and
// what is still missing, at warn level so that `--log-level warn` shows it too.
// Not thread-safe: one waiting thread.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace lcerl {

class LongWait {
 public:
  using Clock = std::chrono::steady_clock;
  // period_seconds: service.wait_warning_seconds, in (0, 86400].
  explicit LongWait(double period_seconds)
      : period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_seconds))) {}

  // Call on every try of the wait. When a period has passed since the start (or the last warning), logs
  // "still waiting after N s for <missing()>"; missing() is only called then.
  void Tick(const std::function<std::string()>& missing);
  // The wait starts again now (what it waited for came, or the time from here on is not waiting: a PAUSE).
  void Restart() {
    start_ = Clock::now();
    next_ = start_ + period_;
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  const Clock::duration period_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point next_ = start_ + period_;
};

}  // namespace lcerl
