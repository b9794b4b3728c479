// TaskScheduler: which rollout worker runs which task, and what to do when a worker goes away.
//
// Tasks queue in submission order. A live worker holds up to tasks_per_worker at once; each queued task goes to
// the least loaded live worker that is not benched (ties: the smallest worker id). Three ways a worker loses its
// tasks, all re-queue them at the queue's front under the same ids (the learner applies a task's transitions
// once, whoever ran it):
//   - its heartbeats stop for lease_seconds: it is dead (a later heartbeat revives it);
//   - it keeps beating but holds nothing and finishes nothing for two heartbeats while tasks are assigned to it,
//     assigned longer ago than assignment_grace_seconds: the assignment never reached it (a volatile sample
//     written while its reader was still matching);
//   - a task of it is unanswered task_timeout_seconds after its assignment: heartbeats alone (a stuck worker, or a
//     sample of another process under a live run's id) never hold a task for longer.
// The last two also bench the worker: no new task for lease_seconds x 2^(strikes - 1), at most 5 minutes, where
// strikes counts such losses since its last accepted result. A result is the only proof of work: what a heartbeat
// claims (tasks done) clears nothing.
// A task's result is taken only from a worker it was assigned to; the first completes it, a second (a re-issued
// task answered twice) is ignored. A worker still running a task that another answered first keeps that slot
// taken until it answers as well (or is found idle, or dies, or task_timeout_seconds pass): it gets no task it
// could not start.
// A worker whose transition writer matched no reader takes no new task (what it holds stays with it): its elite
// episodes would never reach the learner, which would wait for them forever.
// Tasks go out once the caller's writer has matched as many task readers as there are live workers, or when the
// newest worker joined longer than reachability_wait_seconds ago (a heartbeat without a task reader must not stop
// the run; a task sent to it is caught by the rules above).
//
// Plain ids and times in, decisions out: no DDS, no clock of its own (every call that needs the time takes it),
// so tests drive it step by step. Not thread-safe: the coordinator calls it under its mutex.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace lcerl::coordinator {

class TaskScheduler {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    int tasks_per_worker = 1;  // values below 1 mean 1
    double lease_seconds = 5;
    double assignment_grace_seconds = 1;
    double task_timeout_seconds = 60;  // values <= 0 mean none
    double reachability_wait_seconds = 5;
  };
  // What a worker's heartbeat says about its work.
  struct Heartbeat {
    std::string worker;
    uint64_t tasks_running = 0;
    uint64_t tasks_done = 0;  // since the worker started
    // Readers its transition writer matched: 0 means its elite episodes cannot reach the learner (a DDS peer that
    // never matched, say), and it takes no task until this is > 0.
    uint32_t transition_readers = 1;
  };
  struct Assignment {
    uint64_t task = 0;
    std::string worker;
  };
  // What the scheduler did to keep every task running exactly until done (service.json, checkpoints).
  struct Counters {
    uint64_t tasks_reissued = 0;    // re-queued from dead workers
    uint64_t workers_lost = 0;      // lease expiries
    uint64_t assignments_lost = 0;  // re-queued from live workers that never got them
    uint64_t tasks_timed_out = 0;   // re-queued after task_timeout_seconds without a result
    uint64_t results_refused = 0;   // results from a worker the task was never assigned to
  };
  struct HeartbeatOutcome {
    bool joined = false;  // the first heartbeat of this worker
    int requeued = 0;     // its assignments found lost and re-queued
    // Its transition writer has just lost, or found again, every reader (never on its first heartbeat).
    bool lost_learner = false, found_learner = false;
  };
  struct WorkerLoss {
    std::string worker;
    int requeued = 0;
  };

  explicit TaskScheduler(const Options& options);

  // Queues a new task (ids are the caller's, unique).
  void Submit(uint64_t task);
  HeartbeatOutcome OnHeartbeat(const Heartbeat& beat, Clock::time_point now);
  // A result for task from worker `from`. True when it completes the task; false for an unknown task, one already
  // done, or one never assigned to `from` (counted in results_refused).
  bool OnResult(uint64_t task, const std::string& from, Clock::time_point now);
  // Marks the workers silent for the lease as dead and re-queues their tasks.
  std::vector<WorkerLoss> ExpireLeases(Clock::time_point now);
  // Re-queues the tasks unanswered for task_timeout_seconds and benches their workers; returns them by worker.
  std::vector<WorkerLoss> ExpireTasks(Clock::time_point now);
  // Assigns queued tasks to live workers that are not benched, in queue order. Nothing is assigned while fewer
  // than all live workers are reachable (reachable_workers: how many workers' task readers the caller's writer has
  // matched), unless the newest joined reachability_wait_seconds ago or longer.
  std::vector<Assignment> Dispatch(int reachable_workers, Clock::time_point now);

  bool Done(uint64_t task) const;
  // Forgets a done task (its result was taken).
  void Forget(uint64_t task);

  int alive_workers() const;
  // Whether `worker` may take no new task at `now` (see the rules above).
  bool Benched(const std::string& worker, Clock::time_point now) const;
  bool has_workers() const { return !workers_.empty(); }
  size_t queued() const { return queue_.size(); }
  const Counters& counters() const { return counters_; }
  void set_counters(const Counters& counters) { counters_ = counters; }
  // Results accepted per worker id, every worker ever seen (dead ones too).
  std::map<std::string, uint64_t> ResultsPerWorker() const;

 private:
  struct Worker {
    Clock::time_point joined, last_seen, last_assigned, benched_until;
    int in_flight = 0;
    bool dead = false;
    uint64_t results = 0;
    uint64_t last_done = 0;
    int idle_beats = 0;
    int strikes = 0;  // tasks lost or timed out since its last accepted result
    bool reaches_learner = false;  // its last heartbeat's transition_readers > 0
    // Tasks assigned to it that another worker answered first, with when: each holds a slot until it answers too,
    // it is found idle, it dies, or task_timeout_seconds have passed (a copy that never reached it).
    std::map<uint64_t, Clock::time_point> still_running;
  };
  struct Task {
    std::string worker;  // empty while queued
    Clock::time_point assigned;
    std::vector<std::string> assignees;  // every worker it went to
    bool done = false;
  };
  // Puts the unfinished tasks of `worker` back at the queue's front, oldest first; returns how many.
  int Requeue(const std::string& worker);
  // One more strike for the worker: benched from now for lease x 2^(strikes - 1), at most 5 minutes.
  void Strike(Worker& w, Clock::time_point now);

  const Options options_;
  std::map<std::string, Worker> workers_;
  std::map<uint64_t, Task> tasks_;  // submitted and not forgotten
  std::deque<uint64_t> queue_;
  Counters counters_;
};

}  // namespace lcerl::coordinator
