// TaskScheduler: which rollout worker runs which task, and what to do when a worker goes away.
//
// Tasks queue in submission order. A live worker holds up to tasks_per_worker at once; each queued task goes to
// the least loaded live worker (ties: the smallest worker id). Two ways a worker loses its tasks, both re-queue
// them at the queue's front under the same ids (the learner applies a task's transitions once, whoever ran it):
//   - its heartbeats stop for lease_seconds: it is dead (a later heartbeat revives it);
//   - it keeps beating but holds nothing and finishes nothing for two heartbeats while tasks are assigned to it,
//     assigned longer ago than assignment_grace_seconds: the assignment never reached it (a volatile sample
//     written while its reader was still matching).
// The first result for a task completes it; a second (a re-issued task answered twice) is ignored.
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
  };
  // What a worker's heartbeat says about its work.
  struct Heartbeat {
    std::string worker;
    uint64_t tasks_running = 0;
    uint64_t tasks_done = 0;  // since the worker started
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
  };
  struct HeartbeatOutcome {
    bool joined = false;  // the first heartbeat of this worker
    int requeued = 0;     // its assignments found lost and re-queued
  };
  struct WorkerLoss {
    std::string worker;
    int requeued = 0;
  };

  explicit TaskScheduler(const Options& options);

  // Queues a new task (ids are the caller's, unique).
  void Submit(uint64_t task);
  HeartbeatOutcome OnHeartbeat(const Heartbeat& beat, Clock::time_point now);
  // A result for task from worker `from`. True when it completes the task; false for an unknown task or one
  // already done.
  bool OnResult(uint64_t task, const std::string& from);
  // Marks the workers silent for the lease as dead and re-queues their tasks.
  std::vector<WorkerLoss> ExpireLeases(Clock::time_point now);
  // Assigns queued tasks to live workers, in queue order. Nothing is assigned while fewer than all live workers
  // are reachable (reachable_workers: how many workers' task readers the caller's writer has matched).
  std::vector<Assignment> Dispatch(int reachable_workers, Clock::time_point now);

  bool Done(uint64_t task) const;
  // Forgets a done task (its result was taken).
  void Forget(uint64_t task);

  int alive_workers() const;
  bool has_workers() const { return !workers_.empty(); }
  size_t queued() const { return queue_.size(); }
  const Counters& counters() const { return counters_; }
  void set_counters(const Counters& counters) { counters_ = counters; }
  // Results accepted per worker id, every worker ever seen (dead ones too).
  std::map<std::string, uint64_t> ResultsPerWorker() const;

 private:
  struct Worker {
    Clock::time_point last_seen, last_assigned;
    int in_flight = 0;
    bool dead = false;
    uint64_t results = 0;
    uint64_t last_done = 0;
    int idle_beats = 0;
  };
  struct Task {
    std::string worker;  // empty while queued
    bool done = false;
  };
  // Puts the unfinished tasks of `worker` back at the queue's front, oldest first; returns how many.
  int Requeue(const std::string& worker);

  const Options options_;
  std::map<std::string, Worker> workers_;
  std::map<uint64_t, Task> tasks_;  // submitted and not forgotten
  std::deque<uint64_t> queue_;
  Counters counters_;
};

}  // namespace lcerl::coordinator
