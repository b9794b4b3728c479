// SideThread (learner/side_thread.h): the async learner's thread beside the updates.
#include "learner/side_thread.h"

#include <sched.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "learner/cpu_affinity.h"

namespace lcerl::learner {
namespace {

TEST(SideThread, RunsJobsInPostedOrderAndDrainWaitsForAll) {
  SideThread side(3);
  std::mutex mu;
  std::vector<int> done;
  for (int i = 0; i < 20; ++i) {
    side.Post([&, i] {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      std::lock_guard<std::mutex> lock(mu);
      done.push_back(i);
    });
  }
  side.Drain();
  std::lock_guard<std::mutex> lock(mu);
  ASSERT_EQ(done.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(done[i], i);
}

// Post blocks while max_queued jobs wait: the caller is held back instead of the queue growing.
TEST(SideThread, PostBlocksWhileTheQueueIsFull) {
  SideThread side(2);
  std::mutex mu;
  std::condition_variable cv;
  bool started = false, release = false;
  std::atomic<int> posted{0};
  side.Post([&] {
    std::unique_lock<std::mutex> lock(mu);
    started = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
  });
  {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return started; });  // the first job runs (held) and has left the queue
  }
  std::thread poster([&] {
    for (int i = 0; i < 4; ++i) {
      side.Post([] {});
      ++posted;
    }
  });
  // Two wait in the queue; the third Post blocks.
  side.WaitForBlockedPosts(1);
  EXPECT_EQ(posted.load(), 2);
  EXPECT_EQ(side.queued(), 2u);
  {
    std::lock_guard<std::mutex> lock(mu);
    release = true;
  }
  cv.notify_all();
  poster.join();
  side.Drain();
  EXPECT_EQ(posted.load(), 4);
  EXPECT_EQ(side.queued(), 0u);
}

// The destructor runs what is still queued before it joins: no posted job is lost.
TEST(SideThread, DestructionRunsQueuedJobs) {
  std::atomic<int> ran{0};
  {
    SideThread side(8);
    for (int i = 0; i < 8; ++i) side.Post([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ++ran;
    });
  }
  EXPECT_EQ(ran.load(), 8);
}

// Placement: CPU lists start at the caller's CPU and wrap; a pinned side thread runs where it was put.
TEST(CpuAffinity, CpusFromCurrentStartAtTheCallersCpuAndThePinnedSideThreadStaysPut) {
  const std::vector<int> allowed = AllowedCpus();
  ASSERT_FALSE(allowed.empty());
  ASSERT_TRUE(PinThread(pthread_self(), {allowed.back()}));
  // Pinned to one CPU, this thread is allowed only that one now: ask for the original list's order from there.
  const std::vector<int> one = CpusFromCurrent(3);
  EXPECT_EQ(one, std::vector<int>{allowed.back()});
  ASSERT_TRUE(PinThread(pthread_self(), allowed));
  const std::vector<int> two = CpusFromCurrent(2);  // from wherever this thread runs now, then the next allowed
  ASSERT_EQ(two.size(), std::min<size_t>(2, allowed.size()));
  const size_t at = std::find(allowed.begin(), allowed.end(), two[0]) - allowed.begin();
  ASSERT_LT(at, allowed.size());
  if (two.size() == 2) {
    EXPECT_EQ(two[1], allowed[(at + 1) % allowed.size()]);
  }
  SideThread side(1);
  ASSERT_TRUE(side.PinTo({allowed.front()}));
  std::atomic<int> ran_on{-1};
  side.Post([&] { ran_on = sched_getcpu(); });
  side.Drain();
  EXPECT_EQ(ran_on.load(), allowed.front());
}

}  // namespace
}  // namespace lcerl::learner
