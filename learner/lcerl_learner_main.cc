// lcerl-learner: the learner role of the distributed service (docs/architecture.md). Today it joins the run,
// publishes its status on lcerl/status/learner once a second and obeys run control; training over DDS
// (weights, transitions, SGD children, state samples) arrives with the service (issue 6).
#include <spdlog/spdlog.h>

#include "common/dds/role_process.h"

namespace lcerl {
namespace {

int Run(int argc, char** argv) {
  int exit_code = 0;
  auto role = dds::RoleProcess::Start("learner", "The learner: TD3 on the shared replay buffer; publishes actor weights.",
                                      argc, argv, &exit_code);
  if (!role) return exit_code;
  auto status_writer = dds::TopicWriter<msg::LearnerStatus>::Create(role->participant(), dds::TopicId::kLearnerStatus);
  if (!status_writer.ok()) return spdlog::error("{}", status_writer.status().message()), 1;
  msg::LearnerStatus status;
  status.run_id(role->run_id());
  status.process_id(role->process_id());
  while (role->SleepFor(std::chrono::seconds(1))) (*status_writer)->Write(status);
  spdlog::info("stopped");
  return 0;
}

}  // namespace
}  // namespace lcerl

int main(int argc, char** argv) { return lcerl::Run(argc, argv); }
