#include "learner/td3.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <vector>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/malloc_tuning.h"
#include "learner/td3_losses.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/gradient_inputs.h"
#include "tests/support/random_transitions.h"

namespace lcerl::learner {
namespace {

using testing::InitDouble;
using testing::RandomVector;

template <typename LossFn>
void ExpectGradientMatches(std::vector<double>& params, const std::vector<double>& grad, LossFn loss) {
  const double h = 1e-6;
  for (size_t k = 0; k < params.size(); ++k) {
    const double saved = params[k];
    params[k] = saved + h;
    const double plus = loss();
    params[k] = saved - h;
    const double minus = loss();
    params[k] = saved;
    const double numeric = (plus - minus) / (2 * h);
    ASSERT_NEAR(grad[k], numeric, 1e-6 * (1 + std::abs(numeric))) << "param " << k;
  }
}

constexpr int kObs = 3, kAct = 2, kRows = 6, kTotalRows = 10;

TEST(Td3LossTest, CriticLossGradientMatchesFiniteDifferences) {
  const nn::MlpShape shape = nn::CriticShape(kObs, kAct, {7, 5});
  nn::Mlp<double> critic(shape, kRows);
  std::vector<double> params = InitDouble(shape, 1);
  const std::vector<double> input = RandomVector(kRows * (kObs + kAct), 2);
  const std::vector<double> y = RandomVector(kRows, 3);
  std::vector<double> grad(params.size()), d_q(kRows);
  CriticLossGrad(critic, params.data(), input.data(), kObs + kAct, y.data(), kRows, kTotalRows, grad.data(),
                 d_q.data());
  std::vector<double> scratch(params.size());
  ExpectGradientMatches(params, grad, [&] {
    return CriticLossGrad(critic, params.data(), input.data(), kObs + kAct, y.data(), kRows, kTotalRows,
                          scratch.data(), d_q.data());
  });
}

TEST(Td3LossTest, ActorLossGradientMatchesFiniteDifferences) {
  const nn::MlpShape actor_shape = nn::ActorShape(kObs, kAct, 1.5f, {6, 4});
  const nn::MlpShape critic_shape = nn::CriticShape(kObs, kAct, {7, 5});
  nn::Mlp<double> actor(actor_shape, kRows), critic(critic_shape, kRows);
  std::vector<double> actor_params = InitDouble(actor_shape, 4);
  const std::vector<double> critic_params = InitDouble(critic_shape, 5);
  std::vector<double> input = RandomVector(kRows * (kObs + kAct), 6);
  std::vector<double> grad(actor_params.size()), scratch(actor_params.size()), d_q(kRows), d_action(kRows * kAct);
  auto loss = [&](double* g) {
    return ActorLossGrad(actor, actor_params.data(), critic, critic_params.data(), input.data(), kRows, kTotalRows,
                         g, d_q.data(), d_action.data());
  };
  loss(grad.data());
  ExpectGradientMatches(actor_params, grad, [&] { return loss(scratch.data()); });
}

TEST(Td3LossTest, SmoothingNoiseIsClippedThenTheActionIsClipped) {
  // noise_std 0.2, clip 0.5, max_action 1: normals 1 -> +0.2; 10 -> clipped to +0.5; -10 -> -0.5;
  // 0.9 + 0.5 = 1.4 -> 1.0.
  std::vector<float> a = {0.1f, 0.1f, 0.1f, 0.9f};
  const std::vector<float> n = {1.0f, 10.0f, -10.0f, 10.0f};
  SmoothTargetActions(a.data(), n.data(), 4, 0.2f, 0.5f, 1.0f);
  EXPECT_FLOAT_EQ(a[0], 0.3f);
  EXPECT_FLOAT_EQ(a[1], 0.6f);
  EXPECT_FLOAT_EQ(a[2], -0.4f);
  EXPECT_FLOAT_EQ(a[3], 1.0f);
}

TEST(Td3LossTest, BootstrapUsesMinOfTwinsAndStopsOnlyAtTermination) {
  const float r[3] = {1.0f, 2.0f, 3.0f};
  const float terminated[3] = {0.0f, 1.0f, 0.0f};  // row 2 was truncated: stored as not terminated
  const float q1[3] = {10.0f, 10.0f, -5.0f}, q2[3] = {20.0f, 20.0f, 4.0f};
  float y[3];
  BootstrapTargets(r, terminated, q1, q2, 3, 0.5f, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.5f * 10.0f);
  EXPECT_FLOAT_EQ(y[1], 2.0f);
  EXPECT_FLOAT_EQ(y[2], 3.0f + 0.5f * -5.0f);
  BootstrapTargets(r, terminated, q2, static_cast<const float*>(nullptr), 3, 0.5f, y);  // one critic (DDPG)
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.5f * 20.0f);
}

Td3Options SmallOptions(int threads, uint64_t seed) {
  Td3Options o = Td3Options::Td3(kObs, kAct, 2.0f, seed);
  o.hidden = {32, 32};
  o.batch_size = 16;
  o.threads = threads;
  return o;
}

TEST(Td3Test, TargetsOnAHandMadeBatch) {
  Td3 td3(SmallOptions(2, 11));
  const int rows = 4;
  const std::vector<double> next_obs_d = RandomVector(rows * kObs, 12);
  const std::vector<float> next_obs(next_obs_d.begin(), next_obs_d.end());
  const float reward[rows] = {1.0f, -1.0f, 0.5f, 2.0f};
  const float terminated[rows] = {0.0f, 1.0f, 0.0f, 0.0f};  // row 2 = a truncated transition: bootstraps
  const float normals[rows * kAct] = {0.0f, 100.0f, -100.0f, 0.3f, 1.0f, -1.0f, 100.0f, 100.0f};
  float y[rows];
  td3.ComputeTargets(next_obs.data(), reward, terminated, normals, rows, y);

  // The same by hand from the target networks: noise 0.2 * 2 = 0.4 std, clipped at 0.5 * 2 = 1.
  nn::Mlp<float> actor(td3.actor_shape(), 1), critic(td3.critic_shape(), 1);
  for (int r = 0; r < rows; ++r) {
    const float* a = actor.Forward(td3.actor_target().data(), next_obs.data() + r * kObs, 1, kObs);
    float input[kObs + kAct];
    for (int i = 0; i < kObs; ++i) input[i] = next_obs[r * kObs + i];
    for (int j = 0; j < kAct; ++j) {
      const float noise = std::clamp(0.4f * normals[r * kAct + j], -1.0f, 1.0f);
      input[kObs + j] = std::clamp(a[j] + noise, -2.0f, 2.0f);
    }
    const float q1 = critic.Forward(td3.critic_target(0).data(), input, 1, kObs + kAct)[0];
    const float q2 = critic.Forward(td3.critic_target(1).data(), input, 1, kObs + kAct)[0];
    const float expected = terminated[r] ? reward[r] : reward[r] + 0.99f * std::min(q1, q2);
    EXPECT_NEAR(y[r], expected, 1e-5) << "row " << r;
  }
  EXPECT_FLOAT_EQ(y[1], -1.0f);
}

ReplayBuffer RandomBuffer(int n) { return testing::RandomTransitions(n, kObs, kAct, 2.0); }

void ExpectSameParameters(const Td3& a, const Td3& b, bool same) {
  const bool equal = a.actor() == b.actor() && a.actor_target() == b.actor_target() &&
                     a.critic(0) == b.critic(0) && a.critic(1) == b.critic(1) &&
                     a.critic_target(0) == b.critic_target(0) && a.critic_target(1) == b.critic_target(1);
  EXPECT_EQ(equal, same);
}

TEST(Td3Test, SameSeedGivesBitIdenticalParametersWithOneAndTwoThreads) {
  nn::TuneMallocForTraining();
  const ReplayBuffer buffer = RandomBuffer(500);
  Td3 one(SmallOptions(1, 5)), two(SmallOptions(2, 5)), other_seed(SmallOptions(2, 6));
  for (int i = 0; i < 25; ++i) {
    one.Update(buffer);
    two.Update(buffer);
    other_seed.Update(buffer);
  }
  ExpectSameParameters(one, two, true);
  ExpectSameParameters(one, other_seed, false);
  EXPECT_NE(one.actor(), one.actor_target());  // the actor and its target did move
}

TEST(Td3Test, FullSizeNetworksBitIdenticalWithOneAndTwoThreads) {
  // Walker2d sizes and the default batch: Eigen's blocking differs by shape, so check the real one too.
  nn::TuneMallocForTraining();
  ReplayBuffer buffer(1000, 17, 6);
  Rng rng(3);
  std::vector<float> obs(17), act(6), next_obs(17);
  for (int i = 0; i < 1000; ++i) {
    for (float& x : obs) x = static_cast<float>(rng.Normal());
    for (float& x : act) x = static_cast<float>(rng.Uniform(-1, 1));
    for (float& x : next_obs) x = static_cast<float>(rng.Normal());
    buffer.Add(obs.data(), act.data(), static_cast<float>(rng.Normal()), next_obs.data(), false);
  }
  Td3 one(Td3Options::Td3(17, 6, 1.0f, 1)), two([] {
    Td3Options o = Td3Options::Td3(17, 6, 1.0f, 1);
    o.threads = 2;
    return o;
  }());
  for (int i = 0; i < 6; ++i) {
    one.Update(buffer);
    two.Update(buffer);
  }
  ExpectSameParameters(one, two, true);
}

TEST(Td3Test, UpdatesDoNotAllocate) {
  // Containers only (operator new); with AVX-512 the float path does not touch Eigen's malloc either.
  const ReplayBuffer buffer = RandomBuffer(500);
  for (int threads : {1, 2}) {
    Td3 td3(SmallOptions(threads, 5));
    td3.Update(buffer);
    td3.Update(buffer);
    const int64_t before = testing::Allocations();
    for (int i = 0; i < 10; ++i) td3.Update(buffer);
    float obs[kObs] = {0.1f, 0.2f, 0.3f}, action[kAct];
    td3.Act(obs, action);
    EXPECT_EQ(testing::Allocations() - before, 0) << threads << " threads";
  }
}

// CEM-RL's critic update is Update()'s critic half: given the target actor as its target policy, its critics and
// their targets after one step are those of an Update() with policy delay 1 (whose actor step comes after the
// critics' and leaves them be), while its actor and actor target stay where they were. Given another policy, the
// critics move elsewhere. It allocates nothing, on one lane or two.
TEST(Td3Test, UpdateCriticsIsTheCriticHalfOfUpdateWithTheTargetPolicyGiven) {
  const ReplayBuffer buffer = RandomBuffer(500);
  for (int threads : {1, 2}) {
    Td3Options options = SmallOptions(threads, 21);
    options.policy_delay = 1;
    Td3 critics_only(options), whole(options), other_policy(options);
    const std::vector<float> actor_before = critics_only.actor();
    const double loss = critics_only.UpdateCritics(buffer, critics_only.actor_target().data());
    const Td3UpdateStats stats = whole.Update(buffer);
    ASSERT_TRUE(stats.actor_updated);
    EXPECT_EQ(loss, stats.critic_loss);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(critics_only.critic(k), whole.critic(k)) << "critic " << k << ", " << threads << " threads";
      EXPECT_EQ(critics_only.critic_target(k), whole.critic_target(k)) << "critic target " << k;
      EXPECT_NE(critics_only.critic_target(k), other_policy.critic_target(k)) << "the target moved";
    }
    EXPECT_EQ(critics_only.actor(), actor_before);
    EXPECT_EQ(critics_only.actor_target(), actor_before);
    EXPECT_NE(whole.actor(), actor_before);
    EXPECT_EQ(critics_only.updates(), 1);

    std::vector<float> policy = other_policy.actor();
    for (float& w : policy) w *= 1.5f;
    other_policy.UpdateCritics(buffer, policy.data());
    EXPECT_NE(other_policy.critic(0), critics_only.critic(0)) << "the target policy given was not used";

    const int64_t before = testing::Allocations();
    for (int i = 0; i < 5; ++i) critics_only.UpdateCritics(buffer, policy.data());
    EXPECT_EQ(testing::Allocations() - before, 0) << threads << " threads";
  }
}

TEST(Td3Test, DdpgIsOneCriticNoDelay) {
  Td3Options o = Td3Options::Ddpg(kObs, kAct, 1.0f, 3);
  o.hidden = {16};
  o.batch_size = 8;
  Td3 ddpg(o);
  const ReplayBuffer buffer = RandomBuffer(100);
  const std::vector<float> before = ddpg.actor();
  const Td3UpdateStats stats = ddpg.Update(buffer);
  EXPECT_TRUE(stats.actor_updated);  // no policy delay
  EXPECT_NE(ddpg.actor(), before);
}

}  // namespace
}  // namespace lcerl::learner
