// lcerl-learner: the learner of the distributed service (docs/service.md): TD3 on the shared replay buffer, the
// RL actor's own episodes, elite transitions in the coordinator's order; publishes actor weights, SGD children and
// state samples.
#include <spdlog/spdlog.h>

#include "common/dds/role_process.h"
#include "common/nn/malloc_tuning.h"
#include "learner/learner_service.h"

int main(int argc, char** argv) {
  int exit_code = 0;
  auto role = lcerl::dds::RoleProcess::Start(
      "learner", "The learner: TD3 on the shared replay buffer; publishes actor weights.", argc, argv, &exit_code);
  if (!role) return exit_code;
  lcerl::nn::TuneMallocForTraining();  // perf-notes trap 1: Eigen's packing buffers must not mmap per GEMM
  lcerl::learner::LearnerService service(*role);
  if (lcerl::Status s = service.Run(); !s.ok()) {
    spdlog::error("{}", s.ToString());
    return s.code() == lcerl::Status::Code::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
