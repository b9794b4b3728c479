// The sequential reference run of Algorithm 1 (spec "Main loop"): one process, no DDS, every operator called from
// the role libraries that own it (coordinator/, rollout_worker/, learner/), the same functions the distributed
// service calls. A run is a pure function of (config, seed); it is the oracle the service's lockstep mode must
// reproduce. TD3/DDPG configs delegate to the embedded trainer (learner/embedded_trainer.h).
// Writes into out_dir: config.pbtxt, curve.csv, generations.jsonl, output.json and final_actor.pb (docs/lcerl.md),
// checkpoints/reference-<n>.ckpt every checkpoint.interval_steps (the newest two kept), and a progress line to
// stderr every few seconds. Thread safety: concurrent runs need distinct out_dirs.
#pragma once

#include <atomic>
#include <string>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"

namespace lcerl::reference {

using lcerl::Status;

// config must be validated (config::LoadRunConfig does). IOError if out_dir cannot be written; the env registry's
// errors for the task; InvalidArgument for asymmetric action bounds.
// resume: continue from out_dir's newest checkpoint that reads (an unreadable one is named in the log and the one
// before it used; NotFound if none does); the run then ends as the uninterrupted run would, bit for bit (curve.csv
// but its wall_seconds column, generations.jsonl, output.json, final_actor.pb). LCERL checkpoints are taken at the
// top of Algorithm 1's loop (between RL episodes); TD3/DDPG's are the embedded trainer's.
// stop: when it becomes true, the run checkpoints at its next checkpoint point (within one RL episode and
// generation) and returns Cancelled.
Status RunReference(const config::RunConfig& config, const std::string& out_dir, bool resume = false,
                    const std::atomic<bool>* stop = nullptr);

}  // namespace lcerl::reference
