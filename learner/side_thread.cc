#include "learner/side_thread.h"

#include <utility>

#include "learner/cpu_affinity.h"

namespace lcerl::learner {

SideThread::SideThread(size_t max_queued) : max_queued_(max_queued < 1 ? 1 : max_queued), thread_([this] { Loop(); }) {}

SideThread::~SideThread() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SideThread::Post(std::function<void()> job) {
  std::unique_lock<std::mutex> lock(mu_);
  if (queue_.size() >= max_queued_) {
    ++blocked_posts_;
    changed_.notify_all();  // for WaitForBlockedPosts
    changed_.wait(lock, [&] { return queue_.size() < max_queued_; });
    --blocked_posts_;
  }
  queue_.push_back(std::move(job));
  changed_.notify_all();
}

void SideThread::Drain() {
  std::unique_lock<std::mutex> lock(mu_);
  changed_.wait(lock, [&] { return queue_.empty() && !running_job_; });
}

void SideThread::WaitForBlockedPosts(size_t n) {
  std::unique_lock<std::mutex> lock(mu_);
  changed_.wait(lock, [&] { return blocked_posts_ >= n; });
}

size_t SideThread::queued() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queue_.size();
}

bool SideThread::PinTo(const std::vector<int>& cpus) { return PinThread(thread_.native_handle(), cpus); }

void SideThread::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop_, and nothing left to run
    std::function<void()> job = std::move(queue_.front());
    queue_.pop_front();
    running_job_ = true;
    changed_.notify_all();  // a slot is free for Post()
    lock.unlock();
    job();
    lock.lock();
    running_job_ = false;
    changed_.notify_all();
  }
}

}  // namespace lcerl::learner
