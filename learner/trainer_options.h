// TrainerOptions: what a TD3/DDPG learner is, as plain data: the task, the algorithm, the seed and budget, the
// sfujim/TD3 protocol's numbers (start_steps, exploration noise, buffer size), evaluation and checkpoint cadence,
// and the networks' hyperparameters. Read by RlTrainer (learner/rl_trainer.h), which trains by them, and by the
// embedded trainer (learner/embedded_trainer.h), which runs them; filled from a run config by
// learner/trainer_config.h. Plain data; thread-safe to copy.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "common/env/env.h"
#include "common/env/registry.h"
#include "common/util/status.h"
#include "learner/sac.h"
#include "learner/td3.h"

namespace lcerl::learner {

enum class Algorithm { kTd3, kDdpg, kSac };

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

  // Network and update hyperparameters (td3 for kTd3 and kDdpg, sac for kSac). obs_dim, act_dim, max_action and
  // seed are filled from the task and `seed`; for kDdpg num_critics, policy_noise, noise_clip and policy_delay
  // are overridden (Td3Options::Ddpg).
  Td3Options td3;
  SacOptions sac;
};

}  // namespace lcerl::learner
