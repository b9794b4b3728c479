// lcerl-coordinator: the coordinator role of the distributed service (docs/architecture.md). Today it joins the
// run, publishes its status (phase "idle") on lcerl/status/coordinator once a second and obeys run control;
// driving Algorithm 1 over DDS arrives with the service (issue 6).
#include <spdlog/spdlog.h>

#include "common/dds/role_process.h"

namespace lcerl {
namespace {

int Run(int argc, char** argv) {
  int exit_code = 0;
  auto role = dds::RoleProcess::Start("coordinator",
                                      "The coordinator: late-start gate, archive, clustering selection, step counts.",
                                      argc, argv, &exit_code);
  if (!role) return exit_code;
  auto status_writer =
      dds::TopicWriter<msg::CoordinatorStatus>::Create(role->participant(), dds::TopicId::kCoordinatorStatus);
  if (!status_writer.ok()) return spdlog::error("{}", status_writer.status().message()), 1;
  msg::CoordinatorStatus status;
  status.run_id(role->run_id());
  status.process_id(role->process_id());
  status.phase("idle");
  status.budget_steps(static_cast<uint64_t>(role->config().budget().counted_steps()));
  while (role->SleepFor(std::chrono::seconds(1))) (*status_writer)->Write(status);
  spdlog::info("stopped");
  return 0;
}

}  // namespace
}  // namespace lcerl

int main(int argc, char** argv) { return lcerl::Run(argc, argv); }
