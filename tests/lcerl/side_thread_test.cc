// SideThread (learner/side_thread.h): the async learner's thread beside the updates.
#include "learner/side_thread.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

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
  EXPECT_GT(side.busy_seconds(), 20 * 150e-6);
}

// Post blocks while max_queued jobs wait: the caller is held back instead of the queue growing.
TEST(SideThread, PostBlocksWhileTheQueueIsFull) {
  SideThread side(2);
  std::atomic<bool> release{false};
  std::atomic<int> posted{0};
  side.Post([&] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  std::thread poster([&] {
    for (int i = 0; i < 4; ++i) {
      side.Post([] {});
      ++posted;
    }
  });
  // The first job runs (held), two wait; the third Post must block.
  for (int i = 0; i < 200 && posted < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(posted.load(), 2);
  release = true;
  poster.join();
  side.Drain();
  EXPECT_EQ(posted.load(), 4);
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

}  // namespace
}  // namespace lcerl::learner
