// lcerl-worker: a rollout worker of the distributed service (docs/service.md): takes tasks (evaluate, mutate, elite
// episodes, curve measurements) from the coordinator of its run and publishes their results and transitions.
#include <spdlog/spdlog.h>

#include "common/dds/role_process.h"
#include "rollout_worker/worker_service.h"

int main(int argc, char** argv) {
  int exit_code = 0;
  auto role = lcerl::dds::RoleProcess::Start("worker", "A rollout worker: evaluates and mutates actors in MuJoCo.",
                                             argc, argv, &exit_code);
  if (!role) return exit_code;
  lcerl::rollout_worker::WorkerService service(*role);
  if (lcerl::Status s = service.Run(); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
  return 0;
}
