// SAC (learner/sac.h, learner/sac_losses.h): the squashed Gaussian's sample and log-probability against the
// textbook formula, its stable form where the textbook one overflows, the log-std clamp, the soft targets, the
// actor loss on a hand-made network and its gradient by finite differences (in and outside the clamp), the
// temperature's gradient and direction; then the learner: 1 and 2 threads bit-identical, no allocation per
// update, and a checkpoint that continues bit for bit (and refuses a non-finite temperature).
#include "learner/sac.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/malloc_tuning.h"
#include "learner/learner_state.pb.h"
#include "learner/sac_losses.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/gradient_inputs.h"
#include "tests/support/random_transitions.h"

namespace lcerl::learner {
namespace {

// The textbook log-density of a = max_action tanh(mean + std n) (Haarnoja et al. 2018, appendix C), computed
// the naive way: Gaussian log-density of u minus log |da/du|.
double NaiveLogProb(double mean, double log_std, double n, double max_action) {
  const double u = mean + std::exp(log_std) * n;
  const double gaussian = -0.5 * n * n - 0.5 * std::log(2 * std::numbers::pi) - log_std;
  return gaussian - std::log(max_action * (1 - std::tanh(u) * std::tanh(u)));
}

TEST(SacLossTest, SampleAndLogProbabilityMatchTheTextbookFormula) {
  // Two rows, two action dimensions: head rows [mean0 mean1 | log_std0 log_std1].
  const double head[8] = {0.5, -1.2, -1.0, 0.3, /*row 1*/ 0.0, 2.0, -3.0, -0.5};
  const double normals[4] = {0.3, -1.1, 2.0, 0.7};
  const SquashedGaussian policy{2.0f, -20.0f, 2.0f};
  double action[6], log_prob[2];  // stride 3: the action lands in columns 1-2 of a 3-wide row
  SampleSquashedGaussian(head, normals, 2, 2, policy, action + 1, 3, log_prob);
  for (int r = 0; r < 2; ++r) {
    double expected = 0;
    for (int k = 0; k < 2; ++k) {
      const double mean = head[r * 4 + k], log_std = head[r * 4 + 2 + k], n = normals[r * 2 + k];
      EXPECT_NEAR(action[1 + r * 3 + k], 2.0 * std::tanh(mean + std::exp(log_std) * n), 1e-12);
      expected += NaiveLogProb(mean, log_std, n, 2.0);
    }
    EXPECT_NEAR(log_prob[r], expected, 1e-9) << "row " << r;
  }
  double mean_action[2];
  SquashedGaussianMean(head, 1, 2, policy, mean_action, 2);
  EXPECT_NEAR(mean_action[0], 2.0 * std::tanh(0.5), 1e-12);
  EXPECT_NEAR(mean_action[1], 2.0 * std::tanh(-1.2), 1e-12);
}

TEST(SacLossTest, LogProbabilityStaysFiniteWhereTanhSaturatesAndLogStdIsClamped) {
  // u = 20: tanh(u) rounds to 1 in float, the textbook log(1 - tanh^2) is -inf; the stable form gives
  // log(1 - tanh(u)^2) ~ 2 (log 2 - u).
  const float head[2] = {20.0f, -20.0f};  // log_std at the lower bound: std ~ 2e-9
  const float normal[1] = {0.0f};
  const SquashedGaussian policy{1.0f, -20.0f, 2.0f};
  float action[1], log_prob[1];
  SampleSquashedGaussian(head, normal, 1, 1, policy, action, 1, log_prob);
  ASSERT_TRUE(std::isfinite(log_prob[0]));
  EXPECT_NEAR(log_prob[0], -0.5 * std::log(2 * std::numbers::pi) + 20.0 - 2.0 * (std::log(2.0) - 20.0), 1e-3);
  // A log_std above the bound is clamped to it: 5 -> 2 (std e^2).
  const double clamped_head[2] = {0.1, 5.0}, n[1] = {0.4};
  double a[1], lp[1];
  SampleSquashedGaussian(clamped_head, n, 1, 1, policy, a, 1, lp);
  EXPECT_NEAR(a[0], std::tanh(0.1 + std::exp(2.0) * 0.4), 1e-12);
  EXPECT_NEAR(lp[0], NaiveLogProb(0.1, 2.0, 0.4, 1.0), 1e-9);
}

TEST(SacLossTest, SoftTargetsSubtractTheTemperatureTimesLogProbAndStopOnlyAtTermination) {
  const float r[3] = {1.0f, 2.0f, 3.0f};
  const float terminated[3] = {0.0f, 1.0f, 0.0f};  // row 2 was truncated: stored as not terminated
  const float q1[3] = {10.0f, 10.0f, -5.0f}, q2[3] = {20.0f, 20.0f, 4.0f}, log_prob[3] = {-1.0f, 3.0f, 2.0f};
  float y[3];
  SoftBootstrapTargets(r, terminated, q1, q2, log_prob, 3, 0.5f, 0.2f, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.5f * (10.0f + 0.2f));
  EXPECT_FLOAT_EQ(y[1], 2.0f);
  EXPECT_FLOAT_EQ(y[2], 3.0f + 0.5f * (-5.0f - 0.4f));
}

TEST(SacLossTest, ActorLossOnAHandMadeNetwork) {
  // One state s = 1 (obs 1, act 1); the actor is linear: mean = 0.2 s + 0.1, log_std = -0.5 s + 0 (params: W^T
  // then b); the critics are linear in [s, a]: Q1 = 0.3 s + 1.5 a, Q2 = 0.3 s + 0.5 a + 0.05.
  const nn::MlpShape actor_shape{{1, 2}, nn::OutputActivation::kLinear, 1.0f};
  const nn::MlpShape critic_shape{{2, 1}, nn::OutputActivation::kLinear, 1.0f};
  nn::Mlp<double> actor(actor_shape, 1), critic1(critic_shape, 1), critic2(critic_shape, 1);
  const double actor_params[4] = {0.2, -0.5, 0.1, 0.0};
  const double q1_params[3] = {0.3, 1.5, 0.0}, q2_params[3] = {0.3, 0.5, 0.05};
  double input[2] = {1.0, 0.0};
  const double normal[1] = {0.8};
  const double alpha = 0.2;
  std::vector<double> grad(4), log_prob(1), d_q1(1), d_q2(1), d_a1(1), d_a2(1), d_head(2);
  const SacActorScratch<double> scratch{log_prob.data(), d_q1.data(), d_q2.data(), d_a1.data(), d_a2.data(),
                                        d_head.data()};
  double log_prob_sum = 0;
  const SquashedGaussian policy{1.0f, -20.0f, 2.0f};
  const double loss = SacActorLossGrad(actor, actor_params, critic1, q1_params, critic2, q2_params, input, normal, 1,
                                       1, alpha, policy, grad.data(), scratch, &log_prob_sum);
  const double mean = 0.3, log_std = -0.5, u = mean + std::exp(log_std) * 0.8, a = std::tanh(u);
  const double q1 = 0.3 + 1.5 * a, q2 = 0.3 + 0.5 * a + 0.05;
  const double lp = NaiveLogProb(mean, log_std, 0.8, 1.0);
  EXPECT_NEAR(input[1], a, 1e-12);  // the sampled action went into the critics' input
  EXPECT_NEAR(log_prob_sum, lp, 1e-12);
  EXPECT_NEAR(loss, alpha * lp - std::min(q1, q2), 1e-12);
  // By hand: min is Q2 (Q1 - Q2 = a - 0.05 > 0), so dL/da = -0.5; du = dL/da (1 - a^2) + alpha 2a;
  // dL/dmean = du, dL/dlog_std = du std n - alpha; the linear actor's gradient is those times s (W) and 1 (b).
  ASSERT_LT(q2, q1);
  const double d_u = -0.5 * (1 - a * a) + alpha * 2 * a;
  const double d_log_std = d_u * std::exp(log_std) * 0.8 - alpha;
  EXPECT_NEAR(grad[0], d_u, 1e-12);
  EXPECT_NEAR(grad[1], d_log_std, 1e-12);
  EXPECT_NEAR(grad[2], d_u, 1e-12);
  EXPECT_NEAR(grad[3], d_log_std, 1e-12);
}

using testing::InitDouble;
using testing::RandomVector;

constexpr int kObs = 3, kAct = 2, kRows = 6, kTotalRows = 10;

// The fixed inputs of the finite-difference tests: the actor, its inputs, and the raw log-stds its head gives.
const nn::MlpShape kGradActorShape{{kObs, 6, 4, 2 * kAct}, nn::OutputActivation::kLinear, 1.0f};
std::vector<double> GradInput() { return RandomVector(kRows * (kObs + kAct), 7, 2.0); }
std::vector<double> RawLogStds() {
  nn::Mlp<double> actor(kGradActorShape, kRows);
  const std::vector<double> params = InitDouble(kGradActorShape, 4), input = GradInput();
  const double* head = actor.Forward(params.data(), input.data(), kRows, kObs + kAct);
  std::vector<double> raw;
  for (int r = 0; r < kRows; ++r)
    for (int k = 0; k < kAct; ++k) raw.push_back(head[r * 2 * kAct + kAct + k]);
  return raw;
}

// The actor loss's gradient by central differences; both critics must be the smaller one in some rows.
void ExpectActorGradientMatchesFiniteDifferences(const SquashedGaussian& policy) {
  const nn::MlpShape& actor_shape = kGradActorShape;
  const nn::MlpShape critic_shape = nn::CriticShape(kObs, kAct, {7, 5});
  nn::Mlp<double> actor(actor_shape, kRows), critic1(critic_shape, kRows), critic2(critic_shape, kRows);
  std::vector<double> actor_params = InitDouble(actor_shape, 4);
  const std::vector<double> q1 = InitDouble(critic_shape, 5);
  std::vector<double> q2;
  std::vector<double> input = GradInput();
  const std::vector<double> normals = RandomVector(kRows * kAct, 8, 1.5);
  std::vector<double> log_prob(kRows), d_q1(kRows), d_q2(kRows), d_a1(kRows * kAct), d_a2(kRows * kAct),
      d_head(kRows * 2 * kAct);
  const SacActorScratch<double> scratch{log_prob.data(), d_q1.data(), d_q2.data(), d_a1.data(), d_a2.data(),
                                        d_head.data()};
  std::vector<double> grad(actor_params.size()), unused(actor_params.size());
  double log_prob_sum = 0;
  auto loss = [&](double* g) {
    return SacActorLossGrad(actor, actor_params.data(), critic1, q1.data(), critic2, q2.data(), input.data(),
                            normals.data(), kRows, kTotalRows, 0.3, policy, g, scratch, &log_prob_sum);
  };
  // Critic 2: the first initialisation (by seed) with which each critic is the smaller one in some rows, so that
  // the gradient of both branches of the min is checked.
  const auto rows_of = [&](const std::vector<double>& d_q) {
    return std::count_if(d_q.begin(), d_q.end(), [](double d) { return d != 0; });
  };
  for (uint64_t seed = 6; seed < 200; ++seed) {
    q2 = InitDouble(critic_shape, seed);
    loss(grad.data());
    if (rows_of(d_q1) > 0 && rows_of(d_q2) > 0) break;
  }
  ASSERT_GT(rows_of(d_q1), 0) << "Q1 is never the smaller critic: the test would not see its gradient";
  ASSERT_GT(rows_of(d_q2), 0) << "Q2 is never the smaller critic";
  const double h = 1e-6;
  for (size_t k = 0; k < actor_params.size(); ++k) {
    const double saved = actor_params[k];
    actor_params[k] = saved + h;
    const double plus = loss(unused.data());
    actor_params[k] = saved - h;
    const double minus = loss(unused.data());
    actor_params[k] = saved;
    const double numeric = (plus - minus) / (2 * h);
    ASSERT_NEAR(grad[k], numeric, 1e-6 * (1 + std::abs(numeric))) << "param " << k;
  }
}

TEST(SacLossTest, ActorLossGradientMatchesFiniteDifferences) {
  ExpectActorGradientMatchesFiniteDifferences({1.5f, -20.0f, 2.0f});
}

TEST(SacLossTest, ActorLossGradientMatchesFiniteDifferencesWhereTheLogStdIsClamped) {
  // Bounds between the network's own raw log-stds, half-way between neighbours: 3 of the 12 below the lower bound,
  // 3 above the upper, 6 inside (there the gradient flows; outside it must be 0, as the loss is flat there).
  std::vector<double> raw = RawLogStds();
  std::sort(raw.begin(), raw.end());
  const float lo = static_cast<float>((raw[2] + raw[3]) / 2), hi = static_cast<float>((raw[8] + raw[9]) / 2);
  ASSERT_LT(raw[2] + 1e-4, lo);
  ASSERT_LT(lo + 1e-4, raw[3]);
  ASSERT_LT(raw[8] + 1e-4, hi);
  ASSERT_LT(hi + 1e-4, raw[9]);
  ExpectActorGradientMatchesFiniteDifferences({1.0f, lo, hi});
}

TEST(SacLossTest, TemperatureFallsWhenTheEntropyIsAboveTheTarget) {
  // L(log alpha) = -log alpha (mean log pi + target): mean log pi = -3 (entropy 3) against a target of -2.
  EXPECT_DOUBLE_EQ(TemperatureGrad(-12.0, 4, -2.0), 5.0);  // a positive gradient: the step lowers log alpha
  EXPECT_DOUBLE_EQ(TemperatureGrad(4.0, 4, -2.0), 1.0);    // entropy -1, still above -2: falls too
  EXPECT_DOUBLE_EQ(TemperatureGrad(-4.0, 4, 3.0), -2.0);   // entropy 1 below a target of 3: alpha rises
}

SacOptions SmallOptions(int threads, uint64_t seed) {
  SacOptions o;
  o.obs_dim = kObs;
  o.act_dim = kAct;
  o.max_action = 2.0f;
  o.hidden = {32, 32};
  o.batch_size = 16;
  o.threads = threads;
  o.seed = seed;
  return o;
}

ReplayBuffer RandomBuffer(int n) { return testing::RandomTransitions(n, kObs, kAct, 2.0); }

bool SameParameters(const Sac& a, const Sac& b) {
  return a.actor() == b.actor() && a.critic(0) == b.critic(0) && a.critic(1) == b.critic(1) &&
         a.critic_target(0) == b.critic_target(0) && a.critic_target(1) == b.critic_target(1) &&
         a.alpha() == b.alpha();
}

TEST(SacTest, SameSeedGivesBitIdenticalParametersWithOneAndTwoThreads) {
  nn::TuneMallocForTraining();
  const ReplayBuffer buffer = RandomBuffer(500);
  Sac one(SmallOptions(1, 5)), two(SmallOptions(2, 5)), other_seed(SmallOptions(2, 6));
  const std::vector<float> initial = one.actor();
  SacUpdateStats stats;
  for (int i = 0; i < 25; ++i) {
    stats = one.Update(buffer);
    two.Update(buffer);
    other_seed.Update(buffer);
  }
  EXPECT_TRUE(SameParameters(one, two));
  EXPECT_FALSE(SameParameters(one, other_seed));
  EXPECT_NE(one.actor(), initial);
  EXPECT_NE(one.critic(0), one.critic_target(0));
  EXPECT_EQ(one.updates(), 25);
  EXPECT_TRUE(std::isfinite(stats.critic_loss) && std::isfinite(stats.actor_loss) && std::isfinite(stats.entropy));
}

TEST(SacTest, TheTemperatureFollowsTheEntropyTargetAndStaysPutWhenFixed) {
  const ReplayBuffer buffer = RandomBuffer(500);
  // A fresh policy's std is about 1 per dimension: its entropy (about 2.5 for two dimensions at max_action 2)
  // is far above -2, so alpha falls; with a target of 10 it must rise; fixed, it stays.
  Sac falls(SmallOptions(1, 5));
  SacOptions high = SmallOptions(1, 5);
  high.target_entropy = 10;
  Sac rises(high);
  SacOptions fixed_options = SmallOptions(1, 5);
  fixed_options.auto_alpha = false;
  fixed_options.initial_alpha = 0.2;
  Sac fixed(fixed_options);
  SacUpdateStats stats;
  for (int i = 0; i < 20; ++i) {
    stats = falls.Update(buffer);
    rises.Update(buffer);
    fixed.Update(buffer);
  }
  EXPECT_GT(stats.entropy, -2.0);
  EXPECT_LT(falls.alpha(), 1.0);
  EXPECT_GT(rises.alpha(), 1.0);
  EXPECT_NEAR(fixed.alpha(), 0.2, 1e-6);
  EXPECT_DOUBLE_EQ(stats.alpha, falls.alpha());
}

TEST(SacTest, UpdatesAndActionsDoNotAllocate) {
  const ReplayBuffer buffer = RandomBuffer(500);
  for (int threads : {1, 2}) {
    Sac sac(SmallOptions(threads, 5));
    sac.Update(buffer);
    sac.Update(buffer);
    Rng rng(3);
    const int64_t before = testing::Allocations();
    for (int i = 0; i < 10; ++i) sac.Update(buffer);
    float obs[kObs] = {0.1f, 0.2f, 0.3f}, action[kAct];
    sac.Act(obs, action);
    sac.SampleAction(obs, rng, action);
    EXPECT_EQ(testing::Allocations() - before, 0) << threads << " threads";
  }
}

TEST(SacTest, ActionsAreTheMeanOrASampleWithinTheBound) {
  Sac sac(SmallOptions(1, 5));
  const float obs[kObs] = {0.5f, -0.2f, 0.9f};
  float mean[kAct], again[kAct], sample[kAct];
  sac.Act(obs, mean);
  sac.Act(obs, again);
  Rng rng(4);
  sac.SampleAction(obs, rng, sample);
  for (int k = 0; k < kAct; ++k) {
    EXPECT_EQ(mean[k], again[k]);
    EXPECT_NE(mean[k], sample[k]);
    EXPECT_LE(std::abs(sample[k]), 2.0f);
  }
}

TEST(SacTest, TheDeterministicActorIsTheMeanHalfOfTheHeadAsATanhNetwork) {
  const ReplayBuffer buffer = RandomBuffer(500);
  Sac sac(SmallOptions(1, 5));
  for (int i = 0; i < 3; ++i) sac.Update(buffer);
  nn::MlpShape shape;
  std::vector<float> params;
  sac.DeterministicActor(&shape, &params);
  EXPECT_EQ(shape.output, nn::OutputActivation::kTanhScaled);
  EXPECT_EQ(shape.max_action, 2.0f);
  EXPECT_EQ(shape.sizes, (std::vector<int>{kObs, 32, 32, kAct}));
  ASSERT_EQ(params.size(), static_cast<size_t>(nn::ParamCount(shape)));
  nn::Mlp<float> actor(shape, 1);
  Rng rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    float obs[kObs], expected[kAct];
    for (float& x : obs) x = static_cast<float>(rng.Uniform(-1, 1));
    sac.Act(obs, expected);
    const float* got = actor.Forward(params.data(), obs, 1, kObs);
    for (int k = 0; k < kAct; ++k) EXPECT_NEAR(got[k], expected[k], 1e-5) << "trial " << trial;
  }
}

TEST(SacTest, ACheckpointContinuesBitForBitAndANonFiniteTemperatureIsRefused) {
  const ReplayBuffer buffer = RandomBuffer(500);
  Sac original(SmallOptions(1, 5));
  for (int i = 0; i < 5; ++i) original.Update(buffer);
  SacState state;
  original.SaveTo(&state);
  Sac restored(SmallOptions(1, 5));
  ASSERT_TRUE(restored.RestoreFrom(state).ok());
  EXPECT_EQ(restored.updates(), 5);
  for (int i = 0; i < 5; ++i) {
    original.Update(buffer);
    restored.Update(buffer);
  }
  EXPECT_TRUE(SameParameters(original, restored));

  SacState bad = state;
  bad.set_log_alpha(std::nanf(""));
  const Status refused = Sac(SmallOptions(1, 5)).RestoreFrom(bad);
  EXPECT_EQ(refused.code(), Status::Code::kCorruption) << refused.ToString();
  EXPECT_NE(refused.message().find("log_alpha"), std::string::npos) << refused.ToString();
  bad = state;
  bad.mutable_actor()->Add(0.0f);
  EXPECT_FALSE(Sac(SmallOptions(1, 5)).RestoreFrom(bad).ok());
}

}  // namespace
}  // namespace lcerl::learner
