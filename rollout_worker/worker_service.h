// WorkerService: a rollout worker of the distributed service (docs/service.md). Takes the tasks addressed to it
// on lcerl/tasks (EVALUATE, MUTATE, ELITE, MEASURE), runs up to service.tasks_per_worker at once, each on its own
// env instance, and answers each on lcerl/task_results; an ELITE task's transitions go to lcerl/transitions in
// batches of service.transition_batch, before its result. Every draw comes from the stream the task names, so a
// task gives the same result on any worker. Heartbeat on lcerl/status/worker twice a second (the coordinator's
// liveliness signal; tasks_running counts tasks held, running or queued, from which the coordinator notices tasks
// that never arrived). Malformed or foreign tasks are dropped by the reader; a task that fails is answered ok=false.
// A worker that holds no task and has lacked a peer (the coordinator's task writer, a result or heartbeat reader,
// the learner's transition reader) for service.rejoin_seconds rejoins the domain with a new participant
// (RoleProcess::Rejoin), then waits twice as long before the next try, at most 300 s, until every peer is there.
// Test hooks: LCERL_TEST_WORKER_KILL_IN_ELITE=FILE in the environment of several workers: the first of them to run
// an ELITE task creates FILE (O_EXCL, its pid in it) and SIGKILLs itself once the learner acknowledged the task's
// first transition batch (tests/service, worker death); LCERL_TEST_WORKER_STOP_IN_ELITE=FILE: the same with
// SIGSTOP, once (a worker frozen while it holds a task), tried after the kill's. The first to get an elite task,
// not a chosen one: which worker the coordinator hears first and gives tasks to is up to DDS discovery.
// Thread safety: Run() once, from one thread; the DDS callbacks only enqueue.
#pragma once

#include <memory>

#include "common/dds/role_process.h"
#include "common/util/status.h"

namespace lcerl::rollout_worker {

class WorkerService {
 public:
  explicit WorkerService(dds::RoleProcess& role);
  ~WorkerService();
  // Until STOP, SIGINT or SIGTERM. An error if the task's env cannot be made or DDS endpoints fail.
  Status Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl::rollout_worker
