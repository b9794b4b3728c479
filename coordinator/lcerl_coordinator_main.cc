// lcerl-coordinator: the coordinator of the distributed service (docs/service.md): drives Algorithm 1 over DDS and
// writes the run's files (curve.csv, generations.jsonl, output.json, final_actor.pb) into the config's output_dir.
// Exits 0 when the run is done (and tells the other roles to stop), 2 for a config the service does not run.
// --resume continues the run in output_dir from its newest usable checkpoint (the learner is told to load its own).
#include <spdlog/spdlog.h>

#include "common/dds/role_process.h"
#include "coordinator/coordinator_service.h"

int main(int argc, char** argv) {
  int exit_code = 0;
  lcerl::coordinator::CoordinatorOptions options;
  auto role = lcerl::dds::RoleProcess::Start(
      "coordinator", "The coordinator: late-start gate, archive, clustering selection, step counts.", argc, argv,
      &exit_code, [&options](lcerl::ArgParser& p) {
        p.AddBool("resume", &options.resume, "continue the run in output_dir from its newest usable checkpoint");
      });
  if (!role) return exit_code;
  lcerl::coordinator::CoordinatorService service(*role, options);
  if (lcerl::Status s = service.Run(); !s.ok()) {
    spdlog::error("{}", s.ToString());
    return s.code() == lcerl::Status::Code::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
