// EliteInbox fed hand-made TransitionBatches: reassembly, duplicates of re-issued tasks, gaps, shape, capacity,
// the lockstep reads and the async intake.
#include "learner/elite_inbox.h"

#include <gtest/gtest.h>

namespace lcerl::learner {
namespace {

constexpr int kObs = 2, kAct = 1;

// Steps [first, first + count) of task; step k has obs (k, -k), action k/10, reward k, next_obs (k+1, -k-1),
// terminated on step 9.
msg::TransitionBatch Batch(uint64_t task, int first, int count, bool episode_end) {
  msg::TransitionBatch b;
  b.task_id(task);
  b.first_step(static_cast<uint32_t>(first));
  b.count(static_cast<uint32_t>(count));
  b.obs_dim(kObs);
  b.act_dim(kAct);
  b.episode_end(episode_end);
  for (int k = first; k < first + count; ++k) {
    b.obs().insert(b.obs().end(), {float(k), float(-k)});
    b.actions().push_back(k / 10.0f);
    b.rewards().push_back(float(k));
    b.next_obs().insert(b.next_obs().end(), {float(k + 1), float(-k - 1)});
    b.terminated().push_back(k == 9);
  }
  return b;
}

void ExpectStep(const EliteInbox::Step& s, int k) {
  EXPECT_EQ(s.obs, (std::vector<float>{float(k), float(-k)}));
  EXPECT_EQ(s.action, (std::vector<float>{k / 10.0f}));
  EXPECT_EQ(s.reward, float(k));
  EXPECT_EQ(s.next_obs, (std::vector<float>{float(k + 1), float(-k - 1)}));
  EXPECT_EQ(s.terminated, k == 9);
}

TEST(EliteInbox, BatchesReassembleInStepOrderAndEveryStepReadsBack) {
  EliteInbox inbox(kObs, kAct, 8);
  EXPECT_EQ(inbox.Offer(Batch(3, 0, 4, false)).verdict, EliteInbox::Verdict::kTaken);
  EXPECT_EQ(inbox.steps(3), 4);
  EXPECT_FALSE(inbox.episode_ended(3));
  const auto last = inbox.Offer(Batch(3, 4, 6, true));
  EXPECT_EQ(last.taken, 6);
  EXPECT_EQ(inbox.steps(3), 10);
  EXPECT_TRUE(inbox.episode_ended(3));
  EliteInbox::Step step;
  for (int k = 0; k < 10; ++k) {
    inbox.CopyStep(3, k, &step);
    ExpectStep(step, k);
  }
  EXPECT_EQ(inbox.duplicates(), 0u);
}

TEST(EliteInbox, AReissuedTaskRepeatsFromStepZeroAndOnlyItsNewStepsAreTaken) {
  EliteInbox inbox(kObs, kAct, 8);
  inbox.Offer(Batch(5, 0, 3, false));
  // The re-run from 0 overlaps the 3 steps held and brings 2 more.
  const auto again = inbox.Offer(Batch(5, 0, 5, false));
  EXPECT_EQ(again.verdict, EliteInbox::Verdict::kTaken);
  EXPECT_EQ(again.taken, 2);
  EXPECT_EQ(again.duplicates, 3);
  // Wholly held already: a duplicate, and its episode_end is not believed from a batch that brought nothing new.
  const auto old = inbox.Offer(Batch(5, 1, 2, true));
  EXPECT_EQ(old.verdict, EliteInbox::Verdict::kDuplicate);
  EXPECT_FALSE(inbox.episode_ended(5));
  EXPECT_EQ(inbox.steps(5), 5);
  EXPECT_EQ(inbox.duplicates(), 5u);
  EliteInbox::Step step;
  inbox.CopyStep(5, 4, &step);
  ExpectStep(step, 4);
}

TEST(EliteInbox, AGapIsRefusedAndTheTaskWaitsForTheMissingBatch) {
  EliteInbox inbox(kObs, kAct, 8);
  inbox.Offer(Batch(1, 0, 2, false));
  EXPECT_EQ(inbox.Offer(Batch(1, 4, 2, true)).verdict, EliteInbox::Verdict::kGap);
  EXPECT_EQ(inbox.steps(1), 2);
  EXPECT_FALSE(inbox.episode_ended(1));
  EXPECT_EQ(inbox.Offer(Batch(1, 2, 4, true)).taken, 4);
  EXPECT_EQ(inbox.steps(1), 6);
  EXPECT_TRUE(inbox.episode_ended(1));
}

TEST(EliteInbox, WrongDimensionsAndANewTaskBeyondTheCapacityAreRefused) {
  EliteInbox inbox(kObs, kAct, 2);
  msg::TransitionBatch wide = Batch(1, 0, 1, false);
  wide.obs_dim(3);
  EXPECT_EQ(inbox.Offer(wide).verdict, EliteInbox::Verdict::kWrongShape);
  EXPECT_EQ(inbox.pending_tasks(), 0u);
  inbox.Offer(Batch(1, 0, 1, false));
  inbox.Offer(Batch(2, 0, 1, false));
  EXPECT_EQ(inbox.Offer(Batch(3, 0, 1, false)).verdict, EliteInbox::Verdict::kFull);
  EXPECT_EQ(inbox.Offer(Batch(2, 1, 1, false)).verdict, EliteInbox::Verdict::kTaken) << "a held task still grows";
  inbox.MarkApplied(1);
  EXPECT_EQ(inbox.Offer(Batch(3, 0, 1, false)).verdict, EliteInbox::Verdict::kTaken);
}

TEST(EliteInbox, AfterMarkAppliedEveryCopyIsADuplicateAndTheStepsAreGone) {
  EliteInbox inbox(kObs, kAct, 8);
  inbox.Offer(Batch(4, 0, 10, true));
  inbox.MarkApplied(4);
  EXPECT_TRUE(inbox.applied(4));
  EXPECT_EQ(inbox.steps(4), 0);
  EXPECT_EQ(inbox.pending_tasks(), 0u);
  const auto late = inbox.Offer(Batch(4, 0, 10, true));
  EXPECT_EQ(late.verdict, EliteInbox::Verdict::kDuplicate);
  EXPECT_EQ(late.duplicates, 10);
  EXPECT_EQ(inbox.duplicates(), 10u);
  EXPECT_EQ(inbox.pending_tasks(), 0u);
}

TEST(EliteInbox, TakeArrivedTakesEachStepOnceLowestTaskFirstAndCompletesEndedTasks) {
  EliteInbox inbox(kObs, kAct, 8);
  inbox.Offer(Batch(9, 0, 2, true));
  inbox.Offer(Batch(7, 0, 1, false));
  EliteInbox::Step step;
  std::vector<std::pair<uint64_t, int64_t>> seen;  // (task, steps) per arrival; steps < 0 marks a completion
  for (;;) {
    const auto a = inbox.TakeArrived(&step);
    if (a.kind == EliteInbox::Arrival::kNothing) break;
    if (a.kind == EliteInbox::Arrival::kStep) ExpectStep(step, static_cast<int>(a.steps - 1));
    seen.emplace_back(a.task, a.kind == EliteInbox::Arrival::kCompleted ? -a.steps : a.steps);
  }
  // Task 7's first step, then task 9 whole (7 has not ended: it waits for more).
  EXPECT_EQ(seen, (std::vector<std::pair<uint64_t, int64_t>>{{7, 1}, {9, 1}, {9, 2}, {9, -2}}));
  EXPECT_TRUE(inbox.applied(9));
  EXPECT_FALSE(inbox.applied(7));
  inbox.Offer(Batch(7, 1, 1, true));
  auto a = inbox.TakeArrived(&step);
  EXPECT_EQ(a.kind, EliteInbox::Arrival::kStep);
  ExpectStep(step, 1);
  a = inbox.TakeArrived(&step);
  EXPECT_EQ(a.kind, EliteInbox::Arrival::kCompleted);
  EXPECT_EQ(a.steps, 2);
  EXPECT_EQ(inbox.TakeArrived(&step).kind, EliteInbox::Arrival::kNothing);
}

TEST(EliteInbox, RestoreKeepsTheAppliedTasksAndTheDuplicateCountAndDropsHeldSteps) {
  EliteInbox inbox(kObs, kAct, 8);
  inbox.Offer(Batch(2, 0, 3, false));
  inbox.Restore({1, 5}, 42);
  EXPECT_EQ(inbox.pending_tasks(), 0u);
  EXPECT_EQ(inbox.duplicates(), 42u);
  EXPECT_EQ(inbox.Offer(Batch(5, 0, 4, true)).verdict, EliteInbox::Verdict::kDuplicate);
  EXPECT_EQ(inbox.duplicates(), 46u);
  EXPECT_EQ(inbox.applied_tasks(), (std::set<uint64_t>{1, 5}));
}

}  // namespace
}  // namespace lcerl::learner
