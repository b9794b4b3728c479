// RlTrainer: the learner's side of Algorithm 1 for LCERL, shared by the reference runner and the learner service
// so that both train identically: TD3 (paper IV), the shared replay buffer D, the RL actor's personal buffer P,
// the RL actor's action rule (lines 4-6: uniform random before start_steps, else clip(pi(s) + N(0, (0.1 max_a)^2)))
// and the "store, then one update after the warm-up" rule of lines 7 and 31. The embedded TD3/DDPG baseline trains
// through it too, so a baseline and an LCERL run of one seed draw the same numbers until the EA starts; and so
// does the SAC baseline (learner/sac.h), whose actions after the warm-up are its policy's own samples. Every draw
// comes from the run's named streams ("random-actions", "exploration", "rl-episode-reset"; the learner's own).
// Counting steps is the caller's: it passes j in. Not thread-safe: one thread drives an RlTrainer.
#pragma once

#include <cstdint>
#include <memory>

#include "common/config/lcerl_config.pb.h"
#include "common/env/env.h"
#include "common/rng/rng.h"
#include "common/util/status.h"
#include "learner/cemrl_gradient.h"
#include "learner/personal_buffer.h"
#include "learner/replay_buffer.h"
#include "learner/sac.h"
#include "learner/sgd_mutation.h"
#include "learner/td3.h"
#include "learner/trainer_options.h"

namespace lcerl::learner {

class TrainerState;  // learner/learner_state.proto

class RlTrainer {
 public:
  // config must be validated; spec is the task's. InvalidArgument for asymmetric or unequal action bounds.
  static StatusOr<std::unique_ptr<RlTrainer>> Create(const config::RunConfig& config, const env::TaskSpec& spec);
  // The same from options (kDdpg: TD3's networks with DDPG's update, Td3Options::Ddpg) and P's capacity. A
  // trainer with no EA (the embedded baseline) stores every step with rl_step = false and leaves P empty.
  static StatusOr<std::unique_ptr<RlTrainer>> Create(const TrainerOptions& options, const env::TaskSpec& spec,
                                                     int64_t personal_buffer_capacity);

  // The RL actor's action for obs when j = counted_steps steps have been counted before this one.
  void RlAction(int64_t counted_steps, const float* obs, float* action);
  // The noise-free action (evaluation): TD3's pi(s), SAC's max_action tanh(mean).
  void GreedyAction(const float* obs, float* action);

  // Stores one transition in D (and, for the RL actor's own steps, its state in P); then, with j = counted_after
  // (j after counting this step), one TD3 update once j >= start_steps.
  void Train(const float* obs, const float* action, float reward, const float* next_obs, bool terminated,
             bool rl_step, int64_t counted_after);
  // Train's two halves, for the service's async mode, whose updates follow service.update_to_data_ratio instead
  // of one per stored step.
  void Store(const float* obs, const float* action, float reward, const float* next_obs, bool terminated,
             bool rl_step);
  void Update();
  // CEM-RL's gradient steps on *actor (learner/cemrl_gradient.h) with this trainer's TD3 and D (TD3 only; D
  // non-empty). The critics' updates count in updates(); the time of both parts in update_seconds(); a non-finite
  // loss sets health().
  void TrainIndividual(const CemRlGradientOptions& options, Rng& rng, std::vector<float>* actor);

  // What the updates did, for status and metrics: the latest update's critic loss, the latest actor update's
  // mean Q1(s, pi(s)) (= -actor loss; SAC: the soft value mean(min Q - alpha log pi), also -actor loss), and the
  // wall time spent inside Update() so far; the number of updates.
  int64_t updates() const { return td3_ ? td3_->updates() : sac_->updates(); }
  double last_critic_loss() const { return last_critic_loss_; }
  double last_mean_q() const { return last_mean_q_; }
  double update_seconds() const { return update_seconds_; }
  // OK while every update's losses were finite; else Diverged naming the first non-finite loss, its update and
  // the replay buffer's size then. Once diverged, Update does nothing more: callers stop the run at their next
  // check (each step or episode end) instead of training on NaNs.
  const Status& health() const { return health_; }
  // Transitions stored in D so far (RL, elite and baseline steps; never fitness steps, which EVERY_STEP counts in j).
  int64_t stored_transitions() const { return stored_transitions_; }

  // The actor to save as final_actor.pb (common/nn/actor_file.h): TD3's, or SAC's deterministic policy as a
  // max_action tanh network (the mean half of its head).
  void FinalActor(nn::MlpShape* shape, std::vector<float>* params) const;

  // Checkpoints: TD3 or SAC, D (its arrays as blobs pointing into it), P, the RL actor's streams and the figures
  // above.
  // RestoreFrom takes a state saved by a trainer of the same config; InvalidArgument or Corruption otherwise.
  void SaveTo(TrainerState* state, std::vector<io::CheckpointBlob>* blobs) const;
  Status RestoreFrom(const TrainerState& state, const io::CheckpointContents& contents);

  // TD3 (and DDPG, LCERL) trainers only.
  Td3& td3() { return *td3_; }
  const ReplayBuffer& replay() const { return *replay_; }
  const PersonalBuffer& personal() const { return *personal_; }
  Rng& rl_reset_rng() { return rl_reset_rng_; }
  int64_t start_steps() const { return start_steps_; }

 private:
  RlTrainer() = default;
  void UpdateSac();
  env::TaskSpec spec_;
  std::unique_ptr<Td3> td3_;  // exactly one of the two
  std::unique_ptr<Sac> sac_;
  std::unique_ptr<ReplayBuffer> replay_;
  std::unique_ptr<PersonalBuffer> personal_;
  int64_t start_steps_ = 0;
  double exploration_std_ = 0;
  Rng rl_reset_rng_{0}, random_action_rng_{0}, exploration_rng_{0};
  double last_critic_loss_ = 0, last_mean_q_ = 0, update_seconds_ = 0;
  int64_t stored_transitions_ = 0;
  Status health_;
};

// SGD mutation's options from lcerl.sgd_steps / sgd_batch / sgd_lr.
SgdMutationOptions SgdMutationOptionsFromConfig(const config::LcerlConfig& lcerl);

}  // namespace lcerl::learner
