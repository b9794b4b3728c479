#include "learner/two_lane_executor.h"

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
