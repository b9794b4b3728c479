// The embedded TD3/DDPG trainer: one process, no DDS, the sfujim/TD3 protocol on any registered task (or an
// injected env): uniform random actions for the first start_steps steps, then clip(pi(s) + N(0, (0.1 max_a)^2));
// every step stored in the replay buffer (terminated only on true termination: truncation bootstraps) and, once
// counted_steps >= start_steps, one update; every eval_interval steps (and at step 0 and at the budget) a
// noise-free evaluation on a separate env with resets from seed + 100. Writes into out_dir:
//   curve.csv       counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,
//                   best_archive_return_mean,best_archive_return_std   (archive columns empty; %.17g numbers)
//   final_actor.pb  the final actor (common/nn/actor_file.h)
//   checkpoints/trainer-<n>.ckpt  every checkpoint_interval steps, at the end of the episode that reaches it
//                   (io/checkpoint_file.h; the newest two kept): TD3, D, every stream, counts, where curve.csv ends.
//                   With resume, the run continues from the newest one that reads (an unreadable one is named in
//                   the log and the previous one used) and ends as the uninterrupted run would, bit for bit.
// and a progress line to stderr every progress_seconds. The TD3/DDPG baseline of the comparison.
// Every random draw follows from seed. Thread safety: TrainEmbedded may run concurrently on different out_dirs.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/env/env.h"
#include "common/env/registry.h"
#include "common/nn/mlp_shape.h"
#include "learner/evaluation.h"
#include "common/util/status.h"
#include "learner/td3.h"

namespace lcerl::learner {

enum class Algorithm { kTd3, kDdpg };

struct TrainerOptions {
  std::string task = "Hopper-v4";
  env::TaskOptions task_options;
  // If set, makes the envs instead of the registry (tests bring their own tasks); called twice (train, eval).
  std::function<StatusOr<std::unique_ptr<env::Env>>()> env_factory;

  Algorithm algorithm = Algorithm::kTd3;
  uint64_t seed = 0;
  int64_t total_steps = 1'000'000;   // counted env steps (the budget)
  int64_t start_steps = 25'000;      // uniform random actions and no updates before this
  double exploration_noise = 0.1;    // Gaussian std, times max_action
  int64_t replay_capacity = 1'000'000;
  int64_t eval_interval = 5'000;     // counted steps between evaluations
  int eval_episodes = 10;
  uint64_t eval_seed_offset = 100;   // evaluation resets from seed + eval_seed_offset
  double progress_seconds = 5.0;     // 0 = no progress lines
  int64_t checkpoint_interval = 0;   // counted steps between checkpoints; 0 = none
  bool resume = false;               // continue from out_dir/checkpoints (NotFound if none reads)
  std::string config_text;           // bound into checkpoints: a resume under another config is refused
  // Set (by a signal handler, say) to stop: at the end of the current episode a checkpoint is taken and
  // TrainEmbedded returns Cancelled; a resume continues as if nothing had happened.
  const std::atomic<bool>* stop = nullptr;

  // Network and update hyperparameters. obs_dim, act_dim, max_action and seed are filled from the task and
  // `seed`; for kDdpg num_critics, policy_noise, noise_clip and policy_delay are overridden (Td3Options::Ddpg).
  Td3Options td3;
};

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
