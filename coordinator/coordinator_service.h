// CoordinatorService: the coordinator of the distributed service (docs/service.md). Lockstep mode drives
// Algorithm 1 in the reference runner's order: a LearnerCommand per RL episode; after the late-start gate, each
// generation's f_before, children (state samples and SGD children from the learner; MUTATE and EVALUATE tasks on
// workers), archive insertion and clustering selection (generation_selection.h), ELITE tasks whose transitions the
// learner applies in order, and curve rows (the learner's RL-actor measurements plus MEASURE tasks for the best
// archive actor). Owns the archive, the step counts and the run's files: curve.csv, generations.jsonl,
// output.json, final_actor.pb and config.pbtxt in output_dir. Tasks go to workers seen on lcerl/status/worker, at
// most service.tasks_per_worker each; a worker silent for service.worker_lease_seconds is dead and its tasks are
// re-issued (same task id), as are tasks a live worker never received (it holds none, finishes none, for two
// heartbeats). Checks that the learner applied every elite's transitions exactly once; writes service.json
// (learner counts, duplicates dropped, re-issues, results per worker). Async mode: RUN_ASYNC, then generations back
// to back on the learner's reported j, the latest actor as parent, at most one generation's elites unapplied by
// the learner. Publishes STOP on lcerl/control at the end.
// Checkpoints (lockstep mode, docs/service.md): every checkpoint.interval_steps counted steps and on a CHECKPOINT
// run-control request, between two RL episodes (no task in flight, every curve row written), the learner writes
// learner-<n>.ckpt and then the coordinator coordinator-<n>.ckpt into <output_dir>/checkpoints (its newest two
// kept); with options.resume it continues from its newest checkpoint that it and the learner can both read,
// falling back to the previous one with an error naming the damaged file.
// Thread safety: Run() once, from one thread; the DDS callbacks only record arrivals.
#pragma once

#include <memory>

#include "common/dds/role_process.h"
#include "common/util/status.h"

namespace lcerl::coordinator {

struct CoordinatorOptions {
  bool resume = false;  // continue the run in output_dir from its newest usable checkpoint
};

class CoordinatorService {
 public:
  explicit CoordinatorService(dds::RoleProcess& role, const CoordinatorOptions& options = {});
  ~CoordinatorService();
  // The whole run; InvalidArgument for configs the service does not run, IOError for output files, Unavailable
  // when stopped early.
  Status Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl::coordinator
