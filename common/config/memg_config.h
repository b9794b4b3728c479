// MEMG-v0's options in a run config (task.memg, lcerl_config.proto) as the env's parameter set, and their checks.
// The one mapping from MemgTaskConfig to env::memg::MemgParams: every process that makes the run's envs (learner,
// workers, reference runner, lcerl eval) goes through it via episode::TaskOptionsFromConfig. Pure functions.
#pragma once

#include "common/config/lcerl_config.pb.h"
#include "common/env/memg/memg_spec.h"
#include "common/util/status.h"

namespace lcerl::config {

// Unset fields take the proto's defaults, which are the spec's (kDefaultMemgParams).
env::memg::MemgParams MemgParamsFromConfig(const MemgTaskConfig& memg);

// For task.name MEMG-v0: no MuJoCo option is set, the microgrid options are valid and the data loads and is long
// enough for the split. InvalidArgument (or the loader's error) naming the problem.
Status ValidateMemgTaskConfig(const TaskConfig& task);

}  // namespace lcerl::config
