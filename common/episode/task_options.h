// The env options of a run's task (config task.*), for every process that makes the run's envs: the learner, the
// workers and the reference runner must make identical envs. Unset fields keep the task's defaults. Pure function.
#pragma once

#include "common/config/lcerl_config.pb.h"
#include "common/env/registry.h"

namespace lcerl::episode {

env::TaskOptions TaskOptionsFromConfig(const config::TaskConfig& task);

}  // namespace lcerl::episode
