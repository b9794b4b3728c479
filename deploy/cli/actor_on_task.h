// A saved actor with the env it acts in, as `lcerl eval` and `lcerl render` open them: the task from --task or
// the run's config.pbtxt (whose task options, e.g. task.reset_noise_scale, the env gets), the actor file checked
// against the task's observation and action sizes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/env/env.h"
#include "common/nn/actor_file.h"
#include "common/util/status.h"

namespace lcerl {

struct ActorOnTask {
  config::RunConfig config;
  std::unique_ptr<env::Env> env;
  nn::ActorSnapshot actor;
};

struct ActorOnTaskArgs {
  std::string actor_path;
  std::string task;         // empty: the config's task.name
  std::string config_path;  // empty: defaults
  std::vector<std::string> overrides;
};

// Errors name what is wrong: the config or task (InvalidArgument, NotFound), an actor of other sizes than the
// task's (InvalidArgument), or the actor file itself (Corruption, IOError).
StatusOr<ActorOnTask> OpenActorOnTask(const ActorOnTaskArgs& args);

// Whether an OpenActorOnTask error is the actor file's (a run-time failure, exit 1) rather than bad usage (exit 2).
inline bool IsActorFileError(const Status& s) {
  return s.code() == Status::Code::kCorruption || s.code() == Status::Code::kIOError;
}

}  // namespace lcerl
