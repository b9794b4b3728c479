// LearnerService: the learner of the distributed service (docs/service.md). Owns an RlTrainer (TD3, D, P) and, in
// lockstep mode, does exactly what the coordinator's LearnerCommands say, in command order: RL_EPISODE (the RL
// actor's own episode, one update per step), ELITES (the named ELITE tasks' transitions in the order (elite index,
// step), one update each, waiting for transition k before update k), FINISH. Between commands it answers SGD-child
// and state-sample requests from its current state. Learning-curve measurements of the RL actor are taken at the
// exact step a multiple of eval.interval_steps is reached and returned in the LearnerReport. Transitions of a task
// are accepted exactly once (task id + first_step); duplicates are counted and dropped. Async mode (RUN_ASYNC):
// the RL actor's episodes run without waiting, with arrived elite transitions stored and requests answered between
// its steps and TD3 updates at service.update_to_data_ratio, until the budget; progress LearnerReports (command_id
// 0) carry measurements and fully applied elite tasks. Publishes the RL actor on lcerl/weights after every command
// (async: every RL episode) and its status once a second.
// Thread safety: Run() once, from one thread; the DDS callbacks only enqueue (bounded).
#pragma once

#include <memory>

#include "common/dds/role_process.h"
#include "common/util/status.h"

namespace lcerl::learner {

class LearnerService {
 public:
  explicit LearnerService(dds::RoleProcess& role);
  ~LearnerService();
  // Until STOP, SIGINT or SIGTERM. InvalidArgument for configs the service does not run.
  Status Run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl::learner
