// lcerl-worker: a rollout worker of the distributed service (docs/architecture.md). Today it joins the run,
// publishes its heartbeat on lcerl/status/worker once a second and obeys run control; taking tasks
// (evaluate, mutate, elite rollouts) arrives with the service (issue 6).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/dds/role_process.h"

namespace lcerl {
namespace {

int Run(int argc, char** argv) {
  int exit_code = 0;
  auto role = dds::RoleProcess::Start("worker", "A rollout worker: evaluates and mutates actors in MuJoCo.", argc,
                                      argv, &exit_code);
  if (!role) return exit_code;
  auto status_writer = dds::TopicWriter<msg::WorkerStatus>::Create(role->participant(), dds::TopicId::kWorkerStatus);
  if (!status_writer.ok()) return spdlog::error("{}", status_writer.status().message()), 1;
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  msg::WorkerStatus status;
  status.run_id(role->run_id());
  status.worker_id(role->process_id());
  status.host(host);
  while (role->SleepFor(std::chrono::seconds(1))) (*status_writer)->Write(status);
  spdlog::info("stopped");
  return 0;
}

}  // namespace
}  // namespace lcerl

int main(int argc, char** argv) { return lcerl::Run(argc, argv); }
