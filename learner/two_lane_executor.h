// TwoLaneExecutor: runs work that the caller has split into exactly two lanes. With threads == 2, lane 0 runs on
// the calling thread and lane 1 on one persistent worker thread (no thread per call: a TD3 update has 3-4 such
// phases); with threads == 1 the caller runs lane 0 then lane 1. The split is fixed by the caller, never by the
// thread count, so results are bit-identical for 1 and 2 threads as long as the lanes touch disjoint memory.
// With threads == 2 the constructing thread and the worker are pinned to two different CPUs, the caller's current
// one and the next allowed (restored for the caller on destruction): otherwise, beside another busy process, the scheduler may stack both lanes on one core
// and every phase waits for a time slice (measured 48 instead of 577 updates/s). Two lanes pay off only with two
// otherwise idle cores: a lane sharing its core runs at half speed and the other lane waits for it (170-200).
// Run() must be called from the constructing thread; it returns after both lanes finished.
#pragma once

#include <sched.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace lcerl::learner {

// The fixed split of an n-row batch: rows [LaneFirstRow(lane, n), LaneFirstRow(lane, n) + LaneRows(lane, n)).
inline int LaneFirstRow(int lane, int n) { return lane == 0 ? 0 : n / 2; }
inline int LaneRows(int lane, int n) { return lane == 0 ? n / 2 : n - n / 2; }

class TwoLaneExecutor {
 public:
  explicit TwoLaneExecutor(int threads);
  ~TwoLaneExecutor();
  TwoLaneExecutor(const TwoLaneExecutor&) = delete;
  TwoLaneExecutor& operator=(const TwoLaneExecutor&) = delete;

  int threads() const { return worker_.joinable() ? 2 : 1; }
  // The CPUs the two lanes were pinned to (the caller's first), starting at the caller's CPU at construction;
  // empty when not pinned (1 thread, or fewer than two CPUs allowed).
  const std::vector<int>& lane_cpus() const { return lane_cpus_; }

  // task(int lane) for lane 0 and 1.
  template <typename Task>
  void Run(Task& task) {
    RunErased(&Invoke<Task>, &task);
  }

 private:
  template <typename Task>
  static void Invoke(void* task, int lane) {
    (*static_cast<Task*>(task))(lane);
  }
  void RunErased(void (*fn)(void*, int), void* task);
  void WorkerLoop();

  void (*fn_)(void*, int) = nullptr;
  void* task_ = nullptr;
  std::atomic<uint32_t> posted_{0};    // generation of the last posted lane-1 job
  std::atomic<uint32_t> finished_{0};  // generation of the last finished lane-1 job
  std::atomic<bool> stop_{false};
  std::thread worker_;
  cpu_set_t caller_affinity_;
  bool restore_affinity_ = false;
  std::vector<int> lane_cpus_;
};

}  // namespace lcerl::learner
