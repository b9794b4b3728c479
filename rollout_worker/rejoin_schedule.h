// RejoinSchedule: when a worker that lacks a DDS peer leaves the domain and joins it again (WorkerService):
// service.rejoin_seconds after it last had every peer, then twice as long after each rejoin that did not help, at
// most kMaxRejoinSeconds (or rejoin_seconds, if that is longer); every peer there again starts it over. 0 = never.
// Plain times in (each call takes `now`), so tests drive it without sleeping. Not thread-safe.
#pragma once

#include <algorithm>
#include <chrono>

namespace lcerl::rollout_worker {

class RejoinSchedule {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kMaxRejoinSeconds = 300;

  RejoinSchedule(double rejoin_seconds, Clock::time_point now)
      : first_(rejoin_seconds), next_(rejoin_seconds), since_(now) {}

  // Every peer is there.
  void Connected(Clock::time_point now) {
    since_ = now;
    next_ = first_;
  }
  // Whether a rejoin is due: a peer has been missing since Connected() or the last Rejoined() for long enough.
  bool Due(Clock::time_point now) const { return first_ > 0 && WaitedSeconds(now) >= next_; }
  void Rejoined(Clock::time_point now) {
    since_ = now;
    next_ = std::min(2 * next_, std::max(first_, kMaxRejoinSeconds));
  }
  double WaitedSeconds(Clock::time_point now) const { return std::chrono::duration<double>(now - since_).count(); }
  double next_seconds() const { return next_; }

 private:
  const double first_;
  double next_;
  Clock::time_point since_;
};

}  // namespace lcerl::rollout_worker
