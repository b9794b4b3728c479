// TaskScheduler driven by hand-made heartbeats, results and times: dispatch order and load, leases, lost
// assignments, repeated results.
#include "coordinator/task_scheduler.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lcerl::coordinator {
namespace {

using Clock = TaskScheduler::Clock;
using std::chrono::milliseconds;

std::vector<std::pair<uint64_t, std::string>> Pairs(const std::vector<TaskScheduler::Assignment>& assignments) {
  std::vector<std::pair<uint64_t, std::string>> out;
  for (const auto& a : assignments) out.emplace_back(a.task, a.worker);
  return out;
}

TaskScheduler::Options TwoPerWorker() {
  TaskScheduler::Options o;
  o.tasks_per_worker = 2;
  o.lease_seconds = 3;
  o.assignment_grace_seconds = 1;
  return o;
}

TEST(TaskScheduler, NothingIsAssignedUntilEveryLiveWorkerIsReachable) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.Submit(1);
  EXPECT_TRUE(s.Dispatch(1, t0).empty()) << "no worker yet";
  EXPECT_TRUE(s.OnHeartbeat({"a", 0, 0}, t0).joined);
  EXPECT_TRUE(s.OnHeartbeat({"b", 0, 0}, t0).joined);
  EXPECT_FALSE(s.OnHeartbeat({"a", 0, 0}, t0).joined);
  EXPECT_TRUE(s.Dispatch(1, t0).empty()) << "b's reader not matched: a task written now could be lost";
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}}));
}

// A worker whose transition writer matched no reader (its elite episodes could not reach the learner) takes no
// task; once it matched one it takes them. A loss after that is reported once.
TEST(TaskScheduler, AWorkerWhoseTransitionsReachNoReaderTakesNoTask) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  const auto joined = s.OnHeartbeat({"a", 0, 0, /*transition_readers=*/0}, t0);
  EXPECT_TRUE(joined.joined);
  EXPECT_FALSE(joined.lost_learner) << "a first heartbeat often comes before the match: not a loss";
  EXPECT_FALSE(s.OnHeartbeat({"b", 0, 0, 1}, t0).lost_learner);
  for (uint64_t id = 1; id <= 3; ++id) s.Submit(id);
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{1, "b"}, {2, "b"}}))
      << "everything goes to b, up to its slots";
  const auto again = s.OnHeartbeat({"a", 0, 0, 0}, t0 + milliseconds(500));
  EXPECT_FALSE(again.lost_learner);
  EXPECT_TRUE(s.Dispatch(2, t0 + milliseconds(500)).empty()) << "task 3 waits for a worker that reaches the learner";
  const auto found = s.OnHeartbeat({"a", 0, 0, 1}, t0 + milliseconds(1000));
  EXPECT_TRUE(found.found_learner);
  EXPECT_EQ(Pairs(s.Dispatch(2, t0 + milliseconds(1000))), (std::vector<std::pair<uint64_t, std::string>>{{3, "a"}}));
  // Losing its readers keeps what it holds (its lease and task timeout still apply) but stops new tasks.
  const auto lost = s.OnHeartbeat({"a", 1, 0, 0}, t0 + milliseconds(1500));
  EXPECT_TRUE(lost.lost_learner);
  EXPECT_FALSE(s.OnHeartbeat({"a", 1, 0, 0}, t0 + milliseconds(1600)).lost_learner) << "reported once";
  EXPECT_EQ(lost.requeued, 0);
  EXPECT_FALSE(s.Done(3));
  s.Submit(4);
  EXPECT_TRUE(s.OnResult(1, "b", t0));
  EXPECT_EQ(Pairs(s.Dispatch(2, t0 + milliseconds(1500))), (std::vector<std::pair<uint64_t, std::string>>{{4, "b"}}));
}

TEST(TaskScheduler, QueueOrderToTheLeastLoadedWorkerUpToItsSlots) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.OnHeartbeat({"b", 0, 0}, t0);
  for (uint64_t id = 1; id <= 5; ++id) s.Submit(id);
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)),
            (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}, {2, "b"}, {3, "a"}, {4, "b"}}));
  EXPECT_EQ(s.queued(), 1u) << "both workers full";
  EXPECT_TRUE(s.OnResult(2, "b", t0));
  EXPECT_TRUE(s.Done(2));
  EXPECT_FALSE(s.Done(1));
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{5, "b"}}));
  EXPECT_EQ(s.ResultsPerWorker(), (std::map<std::string, uint64_t>{{"a", 0}, {"b", 1}}));
}

TEST(TaskScheduler, ASecondResultAndAResultForAnUnknownTaskAreIgnored) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.Submit(7);
  s.Dispatch(1, t0);
  EXPECT_TRUE(s.OnResult(7, "a", t0));
  EXPECT_FALSE(s.OnResult(7, "a", t0));
  EXPECT_FALSE(s.OnResult(8, "a", t0));
  EXPECT_EQ(s.ResultsPerWorker().at("a"), 1u);
  s.Forget(7);
  EXPECT_FALSE(s.Done(7));
  EXPECT_FALSE(s.OnResult(7, "a", t0)) << "forgotten: its result was taken";
}

// A task re-issued from a dead worker and then answered by that worker (woken) first is done, but the worker it
// went to next still runs it: that worker's slot stays taken until it answers too, so it is not given a task it
// could not start; a worker that drops such a task (idle while holding it) frees the slot and is not benched.
TEST(TaskScheduler, AWorkerStillRunningATaskAnsweredByAnotherKeepsItsSlotUntilItAnswers) {
  TaskScheduler::Options o = TwoPerWorker();  // its lease (3 s) and grace, with one slot
  o.tasks_per_worker = 1;
  TaskScheduler s(o);
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.OnHeartbeat({"b", 0, 0}, t0);
  s.Submit(1);
  ASSERT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}}));
  const auto t1 = t0 + milliseconds(3000);
  s.OnHeartbeat({"b", 0, 0}, t1);
  ASSERT_EQ(s.ExpireLeases(t1).size(), 1u) << "a (stopped) is dead";
  ASSERT_EQ(Pairs(s.Dispatch(1, t1)), (std::vector<std::pair<uint64_t, std::string>>{{1, "b"}}));
  // a wakes and answers first; then it is gone for good.
  s.OnHeartbeat({"a", 1, 0}, t1 + milliseconds(100));
  EXPECT_TRUE(s.OnResult(1, "a", t1 + milliseconds(100)));
  s.OnHeartbeat({"b", 1, 0}, t1 + milliseconds(3200));
  ASSERT_EQ(s.ExpireLeases(t1 + milliseconds(3200)).size(), 1u);
  s.Submit(2);
  EXPECT_TRUE(s.Dispatch(1, t1 + milliseconds(3200)).empty()) << "b still runs task 1: task 2 would only queue";
  EXPECT_FALSE(s.OnResult(1, "b", t0)) << "done already: b's answer is not taken";
  EXPECT_EQ(Pairs(s.Dispatch(1, t1 + milliseconds(3300))), (std::vector<std::pair<uint64_t, std::string>>{{2, "b"}}));
  EXPECT_TRUE(s.OnResult(2, "b", t0));

  // The same, but b drops the task it still held (its heartbeats say it holds nothing, finished nothing).
  // Task `task` goes to a at t; a falls silent, so it is re-issued to b at t + 3 s; a wakes and answers first at
  // t + 3.1 s. a_done, b_done: their heartbeats' tasks_done.
  auto reissued_to_b_answered_by_a = [&](uint64_t task, Clock::time_point t, uint64_t a_done, uint64_t b_done) {
    s.OnHeartbeat({"a", 0, a_done}, t);
    s.OnHeartbeat({"b", 0, b_done}, t);
    s.Submit(task);
    ASSERT_EQ(Pairs(s.Dispatch(2, t)), (std::vector<std::pair<uint64_t, std::string>>{{task, "a"}}));
    s.OnHeartbeat({"b", 0, b_done}, t + milliseconds(3000));
    ASSERT_EQ(s.ExpireLeases(t + milliseconds(3000)).size(), 1u);
    ASSERT_EQ(Pairs(s.Dispatch(1, t + milliseconds(3000))),
              (std::vector<std::pair<uint64_t, std::string>>{{task, "b"}}));
    s.OnHeartbeat({"a", 0, a_done}, t + milliseconds(3100));
    EXPECT_TRUE(s.OnResult(task, "a", t + milliseconds(3100)));
  };
  const auto t2 = t1 + milliseconds(10000);
  reissued_to_b_answered_by_a(3, t2, 1, 2);
  s.Submit(4);
  EXPECT_EQ(Pairs(s.Dispatch(2, t2 + milliseconds(3100))), (std::vector<std::pair<uint64_t, std::string>>{{4, "a"}}));
  const uint64_t lost_before = s.counters().assignments_lost;
  s.OnHeartbeat({"b", 0, 2}, t2 + milliseconds(4500));
  s.OnHeartbeat({"b", 0, 2}, t2 + milliseconds(5000));
  EXPECT_EQ(s.counters().assignments_lost, lost_before) << "nothing of b's was lost: task 3 is done";
  EXPECT_FALSE(s.Benched("b", t2 + milliseconds(5000))) << "dropping a task answered by another is no fault";
  s.Submit(5);
  EXPECT_EQ(Pairs(s.Dispatch(2, t2 + milliseconds(5000))), (std::vector<std::pair<uint64_t, std::string>>{{5, "b"}}));
  EXPECT_TRUE(s.OnResult(5, "b", t2 + milliseconds(5000)));
  EXPECT_TRUE(s.OnResult(4, "a", t2 + milliseconds(5000)));

  // And once more, but b keeps beating as busy and never answers (the copy that reached it is lost in it): the
  // slot is free task_timeout_seconds (60 s) after a's answer, without a strike.
  const auto t3 = t2 + milliseconds(10000);
  reissued_to_b_answered_by_a(6, t3, 2, 3);
  for (int k = 1; k <= 120; ++k) {
    const auto now = t3 + milliseconds(3100 + 500 * k);
    s.OnHeartbeat({"b", 1, 3}, now);
    s.OnHeartbeat({"a", 0, 3}, now);
    s.ExpireLeases(now);
    s.ExpireTasks(now);
  }
  const auto late = t3 + milliseconds(3100 + 500 * 120);
  s.Submit(7);
  s.Submit(8);
  const auto assigned = Pairs(s.Dispatch(2, late));
  EXPECT_NE(std::find(assigned.begin(), assigned.end(), std::pair<uint64_t, std::string>{8, "b"}), assigned.end())
      << "b's slot is free again 60 s after the task it held was answered by a (7 goes to a)";
  EXPECT_FALSE(s.Benched("b", late));
}

TEST(TaskScheduler, ASilentWorkerDiesAtItsLeaseAndItsTasksGoToTheFrontOfTheQueueOldestFirst) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.OnHeartbeat({"b", 0, 0}, t0);
  for (uint64_t id = 1; id <= 5; ++id) s.Submit(id);
  s.Dispatch(2, t0);  // a: 1, 3; b: 2, 4; queued: 5
  EXPECT_TRUE(s.OnResult(3, "a", t0));
  const auto t1 = t0 + milliseconds(2900);
  s.OnHeartbeat({"b", 2, 0}, t1);
  EXPECT_TRUE(s.ExpireLeases(t1).empty()) << "a's lease (3 s) has not run out";
  const auto t2 = t0 + milliseconds(3000);
  const auto lost = s.ExpireLeases(t2);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].worker, "a");
  EXPECT_EQ(lost[0].requeued, 1) << "task 3 was done";
  EXPECT_EQ(s.alive_workers(), 1);
  EXPECT_EQ(s.counters().workers_lost, 1u);
  EXPECT_EQ(s.counters().tasks_reissued, 1u);
  EXPECT_TRUE(s.ExpireLeases(t2 + milliseconds(10)).empty()) << "dead once";
  EXPECT_TRUE(s.OnResult(2, "b", t0));
  EXPECT_EQ(Pairs(s.Dispatch(1, t2)), (std::vector<std::pair<uint64_t, std::string>>{{1, "b"}}))
      << "the re-issued task before the queued one, under its id";
  // a comes back: alive again, and takes the queued task once it is reachable.
  s.OnHeartbeat({"a", 0, 1}, t2);
  EXPECT_EQ(s.alive_workers(), 2);
  EXPECT_TRUE(s.Dispatch(1, t2).empty());
  EXPECT_EQ(Pairs(s.Dispatch(2, t2)), (std::vector<std::pair<uint64_t, std::string>>{{5, "a"}}));
  // The dead worker's late answer to its old task still counts once.
  EXPECT_TRUE(s.OnResult(1, "a", t0));
  EXPECT_FALSE(s.OnResult(1, "b", t0));
}

TEST(TaskScheduler, AssignmentsALiveWorkerNeverGotAreReissuedAfterTwoIdleHeartbeats) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.Submit(1);
  s.Submit(2);
  s.Dispatch(1, t0);
  // Within the grace a worker that shows nothing is not suspect: the tasks may be on their way.
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 0}, t0 + milliseconds(500)).requeued, 0);
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 0}, t0 + milliseconds(900)).requeued, 0);
  // Past it: one idle beat is not enough, two are.
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 0}, t0 + milliseconds(1500)).requeued, 0);
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 0}, t0 + milliseconds(2000)).requeued, 2);
  EXPECT_EQ(s.counters().assignments_lost, 2u);
  EXPECT_EQ(s.counters().tasks_reissued, 0u);
  EXPECT_EQ(s.queued(), 2u);
  // The worker is benched for a lease (3 s): a worker whose reader never matches must not take them back at once.
  EXPECT_TRUE(s.Benched("a", t0 + milliseconds(4900)));
  EXPECT_TRUE(s.Dispatch(1, t0 + milliseconds(4900)).empty());
  EXPECT_EQ(Pairs(s.Dispatch(1, t0 + milliseconds(5000))),
            (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}, {2, "a"}}));
}

TEST(TaskScheduler, ATaskUnansweredPastTheTimeoutGoesToAnotherWorkerAndItsWorkerIsBenched) {
  TaskScheduler::Options o = TwoPerWorker();
  o.tasks_per_worker = 1;
  o.task_timeout_seconds = 10;
  TaskScheduler s(o);
  const Clock::time_point t0;
  // "a" beats as a busy worker that finishes things, but never answers: heartbeats are no proof of work.
  s.OnHeartbeat({"a", 1, 0}, t0);
  s.OnHeartbeat({"b", 0, 0}, t0);
  s.Submit(1);
  s.Submit(2);
  s.Submit(3);
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}, {2, "b"}}));
  EXPECT_TRUE(s.OnResult(2, "b", t0));
  EXPECT_EQ(Pairs(s.Dispatch(2, t0)), (std::vector<std::pair<uint64_t, std::string>>{{3, "b"}}));
  for (int beat = 1; beat <= 9; ++beat) s.OnHeartbeat({"a", 1, static_cast<uint64_t>(beat)}, t0 + std::chrono::seconds(beat));
  EXPECT_TRUE(s.ExpireTasks(t0 + milliseconds(9999)).empty());
  EXPECT_TRUE(s.OnResult(3, "b", t0));
  const auto t1 = t0 + std::chrono::seconds(10);
  s.OnHeartbeat({"a", 1, 10}, t1);
  const auto late = s.ExpireTasks(t1);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].worker, "a");
  EXPECT_EQ(late[0].requeued, 1);
  EXPECT_EQ(s.counters().tasks_timed_out, 1u);
  EXPECT_TRUE(s.ExpireTasks(t1).empty()) << "re-queued once";
  EXPECT_TRUE(s.Benched("a", t1));
  EXPECT_EQ(Pairs(s.Dispatch(2, t1)), (std::vector<std::pair<uint64_t, std::string>>{{1, "b"}}))
      << "the timed-out task, to the worker that works";
  // a is benched for a lease (3 s), then the next strike doubles it: 6 s.
  s.Submit(4);
  EXPECT_TRUE(s.Dispatch(2, t1 + milliseconds(2999)).empty());
  const auto t2 = t1 + std::chrono::seconds(3);
  EXPECT_EQ(Pairs(s.Dispatch(2, t2)), (std::vector<std::pair<uint64_t, std::string>>{{4, "a"}}));
  const auto t3 = t2 + std::chrono::seconds(10);
  s.OnHeartbeat({"a", 1, 20}, t3);
  s.OnHeartbeat({"b", 1, 2}, t3);
  EXPECT_EQ(s.ExpireTasks(t3).size(), 2u) << "a's task 4 and b's task 1 both ran out";
  EXPECT_TRUE(s.Benched("a", t3 + milliseconds(5999)));
  EXPECT_FALSE(s.Benched("a", t3 + std::chrono::seconds(6)));
  // An accepted result is what clears a worker: a's late answer to task 1 counts (the task went to it once),
  // though task 1 is queued again; it is not sent out a third time.
  EXPECT_TRUE(s.OnResult(1, "a", t0));
  EXPECT_FALSE(s.Benched("a", t3));
  EXPECT_EQ(Pairs(s.Dispatch(2, t3)), (std::vector<std::pair<uint64_t, std::string>>{{4, "a"}}));
  EXPECT_EQ(s.queued(), 0u);
}

TEST(TaskScheduler, AResultFromAWorkerTheTaskNeverWentToIsRefused) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.Submit(1);
  s.Dispatch(1, t0);
  EXPECT_FALSE(s.OnResult(1, "demo", t0));
  EXPECT_FALSE(s.Done(1));
  EXPECT_EQ(s.counters().results_refused, 1u);
  EXPECT_TRUE(s.OnResult(1, "a", t0));
  EXPECT_EQ(s.counters().results_refused, 1u);
}

TEST(TaskScheduler, AWorkerWithoutATaskReaderHoldsTasksBackOnlyForTheReachabilityWait) {
  TaskScheduler::Options o = TwoPerWorker();
  o.reachability_wait_seconds = 5;
  TaskScheduler s(o);
  const Clock::time_point t0;
  s.OnHeartbeat({"b", 0, 0}, t0);
  s.Submit(1);
  s.Submit(2);
  // "a" joins at 1 s and its reader never matches: one reader for two live workers.
  const auto t1 = t0 + std::chrono::seconds(1);
  s.OnHeartbeat({"a", 0, 0}, t1);
  EXPECT_TRUE(s.Dispatch(1, t1 + milliseconds(4999)).empty());
  const auto t2 = t1 + std::chrono::seconds(5);
  EXPECT_EQ(Pairs(s.Dispatch(1, t2)), (std::vector<std::pair<uint64_t, std::string>>{{1, "a"}, {2, "b"}}));
  // a's assignment is lost after two idle beats past the grace; it is benched and b takes the task.
  s.OnHeartbeat({"a", 0, 0}, t2 + std::chrono::seconds(2));
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 0}, t2 + std::chrono::seconds(3)).requeued, 1);
  EXPECT_TRUE(s.OnResult(2, "b", t0));
  EXPECT_EQ(Pairs(s.Dispatch(1, t2 + std::chrono::seconds(3))),
            (std::vector<std::pair<uint64_t, std::string>>{{1, "b"}}));
}

TEST(TaskScheduler, ABusyOrFinishingWorkerIsNotSuspected) {
  TaskScheduler s(TwoPerWorker());
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.Submit(1);
  s.Submit(2);
  s.Dispatch(1, t0);
  // Running something, or having finished something since the last beat: the assignments arrived.
  for (int beat = 1; beat <= 4; ++beat)
    EXPECT_EQ(s.OnHeartbeat({"a", 1, 0}, t0 + std::chrono::seconds(beat)).requeued, 0);
  EXPECT_TRUE(s.OnResult(1, "a", t0));
  EXPECT_EQ(s.OnHeartbeat({"a", 0, 1}, t0 + std::chrono::seconds(5)).requeued, 0);
  EXPECT_EQ(s.OnHeartbeat({"a", 1, 1}, t0 + std::chrono::seconds(6)).requeued, 0);
  EXPECT_EQ(s.counters().assignments_lost, 0u);
}

TEST(TaskScheduler, SlotsBelowOneMeanOne) {
  TaskScheduler::Options o;
  o.tasks_per_worker = 0;
  TaskScheduler s(o);
  const Clock::time_point t0;
  s.OnHeartbeat({"a", 0, 0}, t0);
  s.Submit(1);
  s.Submit(2);
  EXPECT_EQ(s.Dispatch(1, t0).size(), 1u);
}

}  // namespace
}  // namespace lcerl::coordinator
