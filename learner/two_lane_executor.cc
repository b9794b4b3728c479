#include "learner/two_lane_executor.h"

#include <immintrin.h>
#include <pthread.h>
#include <sched.h>

#include <chrono>

namespace lcerl::learner {
namespace {

// Spin for up to a few milliseconds before sleeping on a futex. A phase of a TD3 update lasts 0.1-1 ms and the
// gap between updates (an env step) well under a millisecond, so in a training loop neither thread ever sleeps.
// Sleeping is the trap: on a core shared with another process (even a niced one) the scheduler may let that
// process finish its slice (~3 ms) before the woken lane runs, on every phase; measured 185 instead of 577
// updates/s with one niced competitor and a 0.3 ms spin.
constexpr double kSpinSeconds = 0.005;

void AwaitChange(const std::atomic<uint32_t>& value, uint32_t old) {
  if (value.load(std::memory_order_acquire) != old) return;
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration<double>(kSpinSeconds);
  for (int round = 0;; ++round) {
    for (int i = 0; i < 256; ++i) {
      if (value.load(std::memory_order_acquire) != old) return;
      _mm_pause();
    }
    // Past ~50 us, give the core away between polls: should the two lanes ever share a core (pinning refused),
    // a pure spin would hold it for a whole time slice while the other lane waits.
    if (round > 16) sched_yield();
    if (std::chrono::steady_clock::now() >= deadline) break;
  }
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}

// The first two CPUs this process may run on, or false if there are fewer than two.
bool TwoAllowedCpus(int* first, int* second) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return false;
  int found = 0;
  for (int cpu = 0; cpu < CPU_SETSIZE && found < 2; ++cpu) {
    if (CPU_ISSET(cpu, &allowed)) (found++ == 0 ? *first : *second) = cpu;
  }
  return found == 2;
}

void PinTo(pthread_t thread, int cpu) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  pthread_setaffinity_np(thread, sizeof(one), &one);  // best effort: without it the lanes still run, unpinned
}

}  // namespace

TwoLaneExecutor::TwoLaneExecutor(int threads) {
  if (threads < 2) return;
  worker_ = std::thread([this] { WorkerLoop(); });
  int caller_cpu = 0, worker_cpu = 0;
  if (TwoAllowedCpus(&caller_cpu, &worker_cpu) &&
      pthread_getaffinity_np(pthread_self(), sizeof(caller_affinity_), &caller_affinity_) == 0) {
    restore_affinity_ = true;
    PinTo(pthread_self(), caller_cpu);
    PinTo(worker_.native_handle(), worker_cpu);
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
