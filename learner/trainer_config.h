// TrainerOptions from a run config (common/config/lcerl_config.proto): the embedded trainer's view of the fields
// seed, algorithm, task.*, td3.*, budget.counted_steps and eval.*. The config is assumed validated
// (ValidateRunConfig); unset optional fields take the proto's defaults. algorithm LCERL maps to the TD3 learner
// core (the caller decides which runner to use). Pure function; thread-safe.
#pragma once

#include "common/config/lcerl_config.pb.h"
#include "learner/trainer_options.h"

namespace lcerl::learner {

TrainerOptions TrainerOptionsFromConfig(const lcerl::config::RunConfig& config);

}  // namespace lcerl::learner
