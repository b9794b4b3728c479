#include "learner/two_lane_executor.h"

#include <immintrin.h>

namespace lcerl::learner {
namespace {

// Spin briefly before sleeping on a futex: a phase of a TD3 update lasts ~0.1-1 ms and the other lane is usually
// microseconds behind, so a futex wake-up (tens of us) on every phase would cost several percent.
constexpr int kSpinIterations = 20000;

void AwaitChange(const std::atomic<uint32_t>& value, uint32_t old) {
  for (int i = 0; i < kSpinIterations; ++i) {
    if (value.load(std::memory_order_acquire) != old) return;
    _mm_pause();
  }
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}

}  // namespace

TwoLaneExecutor::TwoLaneExecutor(int threads) {
  if (threads >= 2) worker_ = std::thread([this] { WorkerLoop(); });
}

TwoLaneExecutor::~TwoLaneExecutor() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  posted_.notify_one();
  worker_.join();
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
