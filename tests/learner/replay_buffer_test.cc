#include "learner/replay_buffer.h"

#include <gtest/gtest.h>

#include <vector>

namespace lcerl::learner {
namespace {

// Transition i has obs = {i, -i}, act = {10 i}, reward i, next_obs = {i + 1, -i - 1}, terminated = (i % 3 == 0).
void AddNumbered(ReplayBuffer& buffer, int first, int count) {
  std::vector<float> obs, act, reward, next_obs, terminated;
  for (int i = first; i < first + count; ++i) {
    obs.insert(obs.end(), {float(i), float(-i)});
    act.push_back(10.0f * i);
    reward.push_back(float(i));
    next_obs.insert(next_obs.end(), {float(i + 1), float(-i - 1)});
    terminated.push_back(i % 3 == 0 ? 1.0f : 0.0f);
  }
  buffer.AddBatch(count, obs.data(), act.data(), reward.data(), next_obs.data(), terminated.data());
}

TEST(ReplayBufferTest, WrapsAtCapacity) {
  ReplayBuffer buffer(5, 2, 1);
  AddNumbered(buffer, 0, 3);
  EXPECT_EQ(buffer.size(), 3);
  AddNumbered(buffer, 3, 4);  // 7 transitions into 5 slots: 5 and 6 overwrite 0 and 1
  EXPECT_EQ(buffer.size(), 5);
  EXPECT_EQ(buffer.next_slot(), 2);
  EXPECT_EQ(buffer.reward(0), 5.0f);
  EXPECT_EQ(buffer.reward(1), 6.0f);
  EXPECT_EQ(buffer.reward(2), 2.0f);
  EXPECT_EQ(buffer.obs(1)[1], -6.0f);
  EXPECT_EQ(buffer.act(0)[0], 50.0f);
  EXPECT_EQ(buffer.next_obs(1)[0], 7.0f);
  EXPECT_TRUE(buffer.terminated(1));
  EXPECT_FALSE(buffer.terminated(0));
  buffer.Add(buffer.obs(0), buffer.act(0), 9.0f, buffer.next_obs(0), false);
  EXPECT_EQ(buffer.reward(2), 9.0f);
  EXPECT_EQ(buffer.size(), 5);
}

TEST(ReplayBufferTest, SamplesUniformlyAndGathersWholeTransitions) {
  const int n = 10;
  ReplayBuffer buffer(n, 2, 1);
  AddNumbered(buffer, 0, n);
  Rng rng = Rng::Stream(1, "test");
  const int rows = 100000;
  // Gather into one interleaved matrix, as the critic input [obs, act] is filled.
  std::vector<float> input(rows * 3), reward(rows), next_obs(rows * 2), terminated(rows);
  BatchDestination to{input.data(), 3, input.data() + 2, 3, reward.data(), next_obs.data(), 2, terminated.data()};
  buffer.SampleInto(rng, rows, to);
  std::vector<int> counts(n, 0);
  for (int r = 0; r < rows; ++r) {
    const int i = static_cast<int>(reward[r]);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, n);
    ++counts[i];
    ASSERT_EQ(input[r * 3 + 0], float(i));
    ASSERT_EQ(input[r * 3 + 1], float(-i));
    ASSERT_EQ(input[r * 3 + 2], 10.0f * i);
    ASSERT_EQ(next_obs[r * 2], float(i + 1));
    ASSERT_EQ(terminated[r], i % 3 == 0 ? 1.0f : 0.0f);
  }
  // Chi-square with 9 degrees of freedom: 27.9 is its 0.999 quantile.
  double chi2 = 0;
  for (int c : counts) chi2 += (c - rows / double(n)) * (c - rows / double(n)) / (rows / double(n));
  EXPECT_LT(chi2, 27.9);

  // Seeded: the same stream draws the same batch.
  std::vector<float> a(64), b(64);
  Rng r1 = Rng::Stream(2, "test"), r2 = Rng::Stream(2, "test");
  buffer.SampleInto(r1, 64, BatchDestination{.reward = a.data()});
  buffer.SampleInto(r2, 64, BatchDestination{.reward = b.data()});
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace lcerl::learner
