// The sequential reference run of Algorithm 1 (spec "Main loop"): one process, no DDS, every operator called from
// the role libraries that own it (coordinator/, rollout_worker/, learner/), the same functions the distributed
// service calls. A run is a pure function of (config, seed); it is the oracle the service's lockstep mode must
// reproduce. TD3/DDPG configs delegate to the embedded trainer (learner/embedded_trainer.h).
// Writes into out_dir: config.pbtxt, curve.csv, generations.jsonl, output.json and final_actor.pb (docs/lcerl.md),
// and a progress line to stderr every few seconds. Thread safety: concurrent runs need distinct out_dirs.
#pragma once

#include <string>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"

namespace lcerl::reference {

using lcerl::Status;

// config must be validated (config::LoadRunConfig does). IOError if out_dir cannot be written; the env registry's
// errors for the task; InvalidArgument for asymmetric action bounds.
// resume: TD3/DDPG continue from out_dir's newest trainer checkpoint (learner/embedded_trainer.h); LCERL's
// reference runner takes no checkpoints (InvalidArgument: LCERL resumes under the service).
Status RunReference(const config::RunConfig& config, const std::string& out_dir, bool resume = false);

}  // namespace lcerl::reference
