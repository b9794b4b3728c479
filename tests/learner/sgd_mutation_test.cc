// SGD mutation (spec [R]), CEM-RL's gradient step (its critic steps, then SGD mutation's actor steps), the
// personal buffer and state sampling.
#include <gtest/gtest.h>

#include <set>

#include "learner/cemrl_gradient.h"
#include "learner/personal_buffer.h"
#include "learner/replay_buffer.h"
#include "learner/sgd_mutation.h"
#include "learner/state_sampling.h"
#include "learner/td3.h"

namespace lcerl::learner {
namespace {

constexpr int kObs = 4, kAct = 2;

void FillRandom(ReplayBuffer& buffer, int count, Rng& rng) {
  std::vector<float> obs(kObs), act(kAct), next(kObs);
  for (int i = 0; i < count; ++i) {
    for (float& v : obs) v = static_cast<float>(rng.Normal());
    for (float& v : act) v = static_cast<float>(rng.Uniform(-1, 1));
    for (float& v : next) v = static_cast<float>(rng.Normal());
    // A reward that prefers a particular action, so the critic has a slope to climb.
    const float reward = -(act[0] - 0.5f) * (act[0] - 0.5f) + obs[0] * act[1];
    buffer.Add(obs.data(), act.data(), reward, next.data(), false);
  }
}

// A small untrained TD3 and a D of `rows` random transitions (of `capacity`): the three determinism tests' setup.
struct SmallSetup {
  explicit SmallSetup(int rows, int capacity = 500) : td3(Options()), replay(capacity, kObs, kAct) {
    Rng fill(3);
    FillRandom(replay, rows, fill);
  }
  static Td3Options Options() {
    Td3Options options = Td3Options::Td3(kObs, kAct, 1.0f, 6);
    options.hidden = {16};
    return options;
  }
  Td3 td3;
  ReplayBuffer replay;
};

TEST(SgdMutation, RaisesMeanQ1AndLeavesTheCriticUnchanged) {
  Td3Options options = Td3Options::Td3(kObs, kAct, 1.0f, 5);
  options.hidden = {32, 32};
  options.batch_size = 64;
  Td3 td3(options);
  ReplayBuffer replay(2000, kObs, kAct);
  Rng fill(1);
  FillRandom(replay, 2000, fill);
  for (int i = 0; i < 300; ++i) td3.Update(replay);

  const std::vector<float> critic = td3.critic(0), critic_target = td3.critic_target(0), actor = td3.actor();
  std::vector<float> child = td3.actor();
  SgdMutationOptions sgd;
  sgd.steps = 100;
  sgd.batch = 64;
  sgd.lr = 1e-3;
  Rng rng = Rng::Stream(5, "sgd-mutation", 1);
  const SgdMutationStats stats = SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, rng, &child);

  Rng state_rng(2);
  const std::vector<float> states = SampleStates(replay, 256, false, state_rng);
  const double q_parent = MeanQ1(td3.actor_shape(), actor, td3.critic_shape(), critic, states);
  const double q_child = MeanQ1(td3.actor_shape(), child, td3.critic_shape(), critic, states);
  EXPECT_GT(q_child, q_parent + 1e-3);
  EXPECT_LT(stats.loss_last, stats.loss_first);
  EXPECT_NE(child, actor);
  EXPECT_EQ(td3.critic(0), critic);
  EXPECT_EQ(td3.critic_target(0), critic_target);
  EXPECT_EQ(td3.actor(), actor);  // the parent is a copy: untouched
}

// CEM-RL's step is the two parts in their order: the critics' updates with the individual (as it came) as the
// target policy, then the actor's steps against the critic they left. Done by hand on a twin TD3, the same bits;
// the actor steps alone against the critic before would give another individual. The trained individual raises
// mean Q1 under the updated critic, and the learner's own actor is untouched.
TEST(CemRlGradient, IsTheCriticStepsThenTheActorStepsOnTheUpdatedCritic) {
  SmallSetup step(400), by_hand(400), actor_only(400);
  for (int i = 0; i < 50; ++i) step.td3.Update(step.replay), by_hand.td3.Update(by_hand.replay),
                               actor_only.td3.Update(actor_only.replay);
  std::vector<float> individual = step.td3.actor();
  for (size_t k = 0; k < individual.size(); k += 3) individual[k] += 0.05f;  // not the learner's actor
  const std::vector<float> learner_actor = step.td3.actor(), start = individual;

  CemRlGradientOptions options;
  options.critic_steps = 7;
  options.actor = {.steps = 20, .batch = 32, .lr = 1e-3};
  Rng rng = Rng::Stream(9, "cemrl-actor", 3);
  const CemRlGradientStats stats = CemRlGradient(step.td3, step.replay, options, rng, &individual);

  std::vector<float> expected = start;
  for (int i = 0; i < 7; ++i) by_hand.td3.UpdateCritics(by_hand.replay, start.data());
  Rng hand_rng = Rng::Stream(9, "cemrl-actor", 3);
  SgdMutate(by_hand.td3.actor_shape(), by_hand.td3.critic_shape(), by_hand.td3.critic(0), by_hand.replay,
            options.actor, hand_rng, &expected);
  EXPECT_EQ(individual, expected);
  EXPECT_EQ(step.td3.critic(0), by_hand.td3.critic(0));
  EXPECT_EQ(step.td3.critic_target(1), by_hand.td3.critic_target(1));
  EXPECT_NE(step.td3.critic(0), actor_only.td3.critic(0)) << "the critic took no step";

  std::vector<float> on_old_critic = start;
  Rng old_rng = Rng::Stream(9, "cemrl-actor", 3);
  SgdMutate(actor_only.td3.actor_shape(), actor_only.td3.critic_shape(), actor_only.td3.critic(0),
            actor_only.replay, options.actor, old_rng, &on_old_critic);
  EXPECT_NE(individual, on_old_critic);

  Rng state_rng(2);
  const std::vector<float> states = SampleStates(step.replay, 128, false, state_rng);
  EXPECT_GT(MeanQ1(step.td3.actor_shape(), individual, step.td3.critic_shape(), step.td3.critic(0), states),
            MeanQ1(step.td3.actor_shape(), start, step.td3.critic_shape(), step.td3.critic(0), states));
  EXPECT_NE(stats.critic_loss_first, stats.critic_loss_last);
  EXPECT_EQ(step.td3.actor(), learner_actor);
}

TEST(SgdMutation, SameStreamSameChild) {
  SmallSetup setup(500);
  Td3& td3 = setup.td3;
  const ReplayBuffer& replay = setup.replay;
  SgdMutationOptions sgd;
  sgd.steps = 10;
  sgd.batch = 32;
  std::vector<float> a = td3.actor(), b = td3.actor();
  Rng ra(4), rb(4);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, ra, &a);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, rb, &b);
  EXPECT_EQ(a, b);
}

// The two halves of each step on two threads (the learner's lanes) give the bits of running both on one, and a
// different stream gives another child.
TEST(SgdMutation, TwoLanesGiveTheSameChildAsOne) {
  SmallSetup setup(500);
  Td3& td3 = setup.td3;
  const ReplayBuffer& replay = setup.replay;
  SgdMutationOptions sgd;
  sgd.steps = 10;
  sgd.batch = 33;  // odd: unequal halves
  std::vector<float> one = td3.actor(), two = td3.actor(), other = td3.actor();
  Rng r1(4), r2(4), r3(5);
  TwoLaneExecutor lanes(2);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, r1, &one);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, r2, &two, &lanes);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, r3, &other, &lanes);
  EXPECT_EQ(one, two);
  EXPECT_NE(one, other);
  EXPECT_NE(one, td3.actor());
}

// The async learner's path: states drawn at the request, the mutation later on its side thread while D moves on.
// The child is the one SgdMutate would have made from D as it was, and later rows of D do not change it.
TEST(SgdMutation, StatesDrawnBeforehandGiveTheSameChild) {
  SmallSetup setup(300, 400);
  Td3& td3 = setup.td3;
  ReplayBuffer& replay = setup.replay;
  SgdMutationOptions sgd;
  sgd.steps = 7;
  sgd.batch = 33;
  std::vector<float> direct = td3.actor(), later = td3.actor();
  Rng r1(4), r2(4);
  SgdMutate(td3.actor_shape(), td3.critic_shape(), td3.critic(0), replay, sgd, r1, &direct);
  const std::vector<float> states = SampleSgdStates(replay, sgd, r2);
  ASSERT_EQ(states.size(), static_cast<size_t>(7 * 33 * kObs));
  Rng more(9);
  FillRandom(replay, 400, more);  // D changes (and wraps) before the mutation runs
  SgdMutateOnStates(td3.actor_shape(), td3.critic_shape(), td3.critic(0), states, sgd, &later);
  EXPECT_EQ(direct, later);
  EXPECT_EQ(r1.Below(1u << 30), r2.Below(1u << 30));  // the same draws were taken from the stream
}

TEST(PersonalBuffer, KeepsTheLastCapacityStates) {
  PersonalBuffer buffer(3, 1);
  for (int i = 0; i < 5; ++i) {
    const float v = static_cast<float>(i);
    buffer.Add(&v);
  }
  EXPECT_EQ(buffer.size(), 3);
  std::multiset<float> held;
  for (int64_t s = 0; s < buffer.size(); ++s) held.insert(*buffer.obs(s));
  EXPECT_EQ(held, (std::multiset<float>{2, 3, 4}));
}

TEST(StateSampling, WithoutReplacementIsDistinctAndCapped) {
  Rng rng(1);
  const std::vector<int64_t> slots = SampleSlots(100, 40, false, rng);
  EXPECT_EQ(slots.size(), 40u);
  EXPECT_EQ(std::set<int64_t>(slots.begin(), slots.end()).size(), 40u);
  const std::vector<int64_t> all = SampleSlots(10, 256, false, rng);
  EXPECT_EQ(std::set<int64_t>(all.begin(), all.end()), (std::set<int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  const std::vector<int64_t> with = SampleSlots(10, 256, true, rng);
  EXPECT_EQ(with.size(), 256u);
  for (int64_t s : with) EXPECT_LT(s, 10);
}

TEST(StateSampling, GathersStatesFromEitherBuffer) {
  PersonalBuffer personal(8, 2);
  for (int i = 0; i < 8; ++i) {
    const float obs[2] = {static_cast<float>(i), static_cast<float>(10 * i)};
    personal.Add(obs);
  }
  Rng rng(2);
  const std::vector<float> states = SampleStates(personal, 5, false, rng);
  ASSERT_EQ(states.size(), 10u);
  for (int r = 0; r < 5; ++r) EXPECT_EQ(states[2 * r + 1], 10 * states[2 * r]);
}

}  // namespace
}  // namespace lcerl::learner
