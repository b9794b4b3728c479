// SideThread: one background thread that runs posted jobs in the order they were posted. The async learner puts
// the work its update loop need not wait for (SGD children, learning-curve evaluations) here, so that TD3 updates
// go on while it runs instead of stopping for it. Post() blocks while max_queued jobs wait: back-pressure instead
// of an unbounded queue. A job owns copies of what it reads; it must not call Post() or Drain().
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lcerl::learner {

class SideThread {
 public:
  explicit SideThread(size_t max_queued);
  ~SideThread();  // runs the jobs still queued, then joins
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;

  void Post(std::function<void()> job);
  // Returns once every job posted before the call has finished.
  void Drain();
  // Jobs waiting (not the one running). Returns once n Post() calls are blocked on a full queue (tests, to see
  // the back-pressure without timing it).
  size_t queued() const;
  void WaitForBlockedPosts(size_t n);
  // Restricts the thread to cpus (learner/cpu_affinity.h: e.g. the CPUs the TD3 lanes do not use).
  bool PinTo(const std::vector<int>& cpus);

 private:
  void Loop();

  const size_t max_queued_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> queue_;
  bool running_job_ = false, stop_ = false;
  size_t blocked_posts_ = 0;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace lcerl::learner
