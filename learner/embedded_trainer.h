// The embedded TD3/DDPG/SAC trainer: one process, no DDS, the sfujim/TD3 protocol on any registered task (or an
// injected env), which is Algorithm 1's RL actor alone, so it runs on the same RlTrainer and RunEpisode: uniform
// random actions for the first start_steps steps, then clip(pi(s) + N(0, (0.1 max_a)^2)) (SAC: a sample of its
// policy); every step stored in the
// replay buffer (terminated only on true termination: truncation bootstraps) and, once counted_steps >=
// start_steps, one update; every eval_interval steps (and at step 0 and at the budget) a
// noise-free evaluation on a separate env with resets from seed + 100. Writes into out_dir:
//   curve.csv       counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,
//                   best_archive_return_mean,best_archive_return_std   (archive columns empty; %.17g numbers)
//   final_actor.pb  the final actor (common/nn/actor_file.h; SAC: its deterministic policy)
//   checkpoints/trainer-<n>.ckpt  every checkpoint_interval steps, at the end of the episode that reaches it
//                   (io/checkpoint_file.h; the newest two kept): TD3, D, every stream, counts, where curve.csv ends.
//                   With resume, the run continues from the newest one that reads (an unreadable one is named in
//                   the log and the previous one used) and ends as the uninterrupted run would, bit for bit.
// and a progress line to stderr every progress_seconds. The TD3/DDPG baseline of the comparison.
// Every random draw follows from seed. Thread safety: TrainEmbedded may run concurrently on different out_dirs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/util/status.h"
#include "learner/evaluation.h"
#include "learner/trainer_options.h"

namespace lcerl::learner {

struct TrainerResult {
  EvalResult final_eval;
  double wall_seconds = 0;
  int64_t counted_steps = 0;
  std::vector<float> final_actor;
  nn::MlpShape actor_shape;
};

// InvalidArgument for inconsistent options (e.g. non-positive intervals, asymmetric action bounds), the env
// registry's errors for the task, IOError if out_dir cannot be written, Cancelled after *stop (checkpoint taken).
// result may be null.
Status TrainEmbedded(const TrainerOptions& options, const std::string& out_dir, TrainerResult* result = nullptr);

}  // namespace lcerl::learner
