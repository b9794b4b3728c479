#include "learner/two_lane_executor.h"

#include "learner/cpu_affinity.h"

#include <immintrin.h>
#include <pthread.h>
#include <sched.h>

#include <chrono>

namespace lcerl::learner {
namespace {

// Spin for up to 5 ms before sleeping on a futex: a phase of a TD3 update lasts 0.1-1 ms and the gap between
// updates (an env step) is shorter, so in a training loop neither lane sleeps and no wake-up latency is paid.
// No sched_yield(): it would hand the core to any other runnable process for a whole slice.
constexpr double kSpinSeconds = 0.005;

void AwaitChange(const std::atomic<uint32_t>& value, uint32_t old) {
  if (value.load(std::memory_order_acquire) != old) return;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kSpinSeconds);
  for (;;) {
    for (int i = 0; i < 256; ++i) {
      if (value.load(std::memory_order_acquire) != old) return;
      _mm_pause();
    }
    if (std::chrono::steady_clock::now() >= deadline) break;
  }
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}

}  // namespace

TwoLaneExecutor::TwoLaneExecutor(int threads) {
  if (threads < 2) return;
  worker_ = std::thread([this] { WorkerLoop(); });
  const std::vector<int> cpus = CpusFromCurrent(2);
  if (cpus.size() == 2 && pthread_getaffinity_np(pthread_self(), sizeof(caller_affinity_), &caller_affinity_) == 0) {
    // Best effort: without it the lanes still run, unpinned.
    restore_affinity_ = PinThread(pthread_self(), {cpus[0]});
    if (PinThread(worker_.native_handle(), {cpus[1]})) lane_cpus_ = cpus;
  }
}

TwoLaneExecutor::~TwoLaneExecutor() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  posted_.notify_one();
  worker_.join();
  if (restore_affinity_) pthread_setaffinity_np(pthread_self(), sizeof(caller_affinity_), &caller_affinity_);
}

void TwoLaneExecutor::RunErased(void (*fn)(void*, int), void* task) {
  if (!worker_.joinable()) {
    fn(task, 0);
    fn(task, 1);
    return;
  }
  fn_ = fn;
  task_ = task;
  const uint32_t generation = posted_.load(std::memory_order_relaxed) + 1;
  posted_.store(generation, std::memory_order_release);
  posted_.notify_one();
  fn(task, 0);
  AwaitChange(finished_, generation - 1);
}

void TwoLaneExecutor::WorkerLoop() {
  uint32_t seen = 0;
  for (;;) {
    AwaitChange(posted_, seen);
    seen = posted_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    fn_(task_, 1);
    finished_.store(seen, std::memory_order_release);
    finished_.notify_one();
  }
}

}  // namespace lcerl::learner
