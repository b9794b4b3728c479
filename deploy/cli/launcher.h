// Launcher: one run of the distributed service on this host (`lcerl train --runner service`): a coordinator, a
// learner and N workers as child processes, found next to the running binary (or in bin_dir). Each child's
// output lines are prefixed with its name ("coordinator | ..."); one combined progress line is printed from the
// status topics every few seconds, and each child's lines also go to <out_dir>/logs/<child>.log (appended to, so
// a resumed run continues them); SIGINT/SIGTERM stop every child cleanly, in lockstep mode after asking the
// coordinator for a checkpoint (run control CHECKPOINT) and waiting for it (a second signal stops at once). A failing learner or coordinator
// stops the run; a failing worker is reported and the run goes on while a worker is left (its tasks are
// re-issued). Not thread-safe; call once from main().
#pragma once

#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"

namespace lcerl::launcher {

struct LaunchOptions {
  // The arguments that reproduce `config` in a child: --config FILE and --set a.b=V, in order. The launcher adds
  // run_id, output_dir and the worker count.
  std::vector<std::string> config_args;
  config::RunConfig config;          // validated, with every override applied
  std::string out_dir;
  int domain = -1;                   // -1: dds.domain of the config
  std::string discovery_server;
  std::string security_dir;          // --security: passed to every child; empty: dds.security_dir of the config
  std::string log_level = "info";
  std::string bin_dir;               // where lcerl-coordinator/-learner/-worker are; empty: next to this binary
  double progress_seconds = 5;
  bool resume = false;               // the coordinator continues from the run's newest usable checkpoint
};

enum class Outcome { kCompleted, kInterrupted, kFailed };

// kCompleted when the coordinator finished the run and every child exited 0; kInterrupted after SIGINT/SIGTERM;
// kFailed otherwise, with *failure naming the child(ren) and exit codes.
Outcome Launch(const LaunchOptions& options, std::string* failure);

}  // namespace lcerl::launcher
