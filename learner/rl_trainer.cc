#include "learner/rl_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/util/text.h"
#include "learner/learner_state.pb.h"
#include "learner/trainer_config.h"

namespace lcerl::learner {

StatusOr<std::unique_ptr<RlTrainer>> RlTrainer::Create(const config::RunConfig& config, const env::TaskSpec& spec) {
  return Create(TrainerOptionsFromConfig(config), spec, config.lcerl().personal_buffer());
}

StatusOr<std::unique_ptr<RlTrainer>> RlTrainer::Create(const TrainerOptions& options, const env::TaskSpec& spec,
                                                     int64_t personal_buffer_capacity) {
  // The actor's tanh scale is one number (sfujim's max_action = high[0]): insist that the bounds allow it.
  const double max_action = spec.action_high.at(0);
  for (int i = 0; i < spec.action_dim; ++i) {
    if (spec.action_high[i] != max_action || spec.action_low[i] != -max_action) {
      return Status::InvalidArgument(spec.name + ": action bounds are not symmetric and equal in every dimension");
    }
  }
  std::unique_ptr<RlTrainer> self(new RlTrainer());
  self->spec_ = spec;
  Td3Options td3 = options.td3;
  td3.obs_dim = spec.obs_dim;
  td3.act_dim = spec.action_dim;
  td3.max_action = static_cast<float>(max_action);
  td3.seed = options.seed;
  if (options.algorithm == Algorithm::kDdpg) {
    const Td3Options ddpg = Td3Options::Ddpg(td3.obs_dim, td3.act_dim, td3.max_action, td3.seed);
    td3.num_critics = ddpg.num_critics;
    td3.policy_noise = ddpg.policy_noise;
    td3.noise_clip = ddpg.noise_clip;
    td3.policy_delay = ddpg.policy_delay;
  }
  if (options.algorithm == Algorithm::kSac) {
    SacOptions sac = options.sac;
    sac.obs_dim = spec.obs_dim;
    sac.act_dim = spec.action_dim;
    sac.max_action = static_cast<float>(max_action);
    sac.seed = options.seed;
    self->sac_ = std::make_unique<Sac>(sac);
  } else {
    self->td3_ = std::make_unique<Td3>(td3);
  }
  // Never more slots than the budget can fill.
  self->replay_ = std::make_unique<ReplayBuffer>(
      std::min(options.replay_capacity, std::max<int64_t>(options.total_steps, 1)), spec.obs_dim, spec.action_dim);
  self->personal_ = std::make_unique<PersonalBuffer>(personal_buffer_capacity, spec.obs_dim);
  self->start_steps_ = options.start_steps;
  self->exploration_std_ = options.exploration_noise * max_action;
  self->rl_reset_rng_ = Rng::Stream(options.seed, "rl-episode-reset");
  self->random_action_rng_ = Rng::Stream(options.seed, "random-actions");
  self->exploration_rng_ = Rng::Stream(options.seed, "exploration");
  return self;
}

void RlTrainer::RlAction(int64_t counted_steps, const float* obs, float* action) {
  if (counted_steps < start_steps_) {
    for (int i = 0; i < spec_.action_dim; ++i) {
      action[i] = static_cast<float>(random_action_rng_.Uniform(spec_.action_low[i], spec_.action_high[i]));
    }
    return;
  }
  if (sac_) return sac_->SampleAction(obs, exploration_rng_, action);  // within the bounds by its tanh
  td3_->Act(obs, action);
  for (int i = 0; i < spec_.action_dim; ++i) {
    const double noisy = action[i] + exploration_rng_.Normal(0.0, exploration_std_);
    action[i] = static_cast<float>(std::clamp(noisy, spec_.action_low[i], spec_.action_high[i]));
  }
}

void RlTrainer::GreedyAction(const float* obs, float* action) {
  if (sac_) sac_->Act(obs, action);
  else td3_->Act(obs, action);
}

void RlTrainer::FinalActor(nn::MlpShape* shape, std::vector<float>* params) const {
  if (td3_) {
    *shape = td3_->actor_shape();
    *params = td3_->actor();
    return;
  }
  sac_->DeterministicActor(shape, params);
}

void RlTrainer::Train(const float* obs, const float* action, float reward, const float* next_obs, bool terminated,
                      bool rl_step, int64_t counted_after) {
  Store(obs, action, reward, next_obs, terminated, rl_step);
  if (counted_after >= start_steps_) Update();
}

void RlTrainer::Store(const float* obs, const float* action, float reward, const float* next_obs, bool terminated,
                      bool rl_step) {
  replay_->Add(obs, action, reward, next_obs, terminated);
  ++stored_transitions_;
  if (rl_step) personal_->Add(obs);
}

void RlTrainer::TrainIndividual(const CemRlGradientOptions& options, Rng& rng, std::vector<float>* actor) {
  if (!health_.ok()) return;
  const auto start = std::chrono::steady_clock::now();
  const CemRlGradientStats stats = CemRlGradient(*td3_, *replay_, options, rng, actor);
  update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.critic_steps > 0) last_critic_loss_ = stats.critic_loss_last;
  if (options.actor.steps > 0) last_mean_q_ = -stats.actor.loss_last;
  const bool finite = std::isfinite(stats.critic_loss_first) && std::isfinite(stats.critic_loss_last) &&
                      std::isfinite(stats.actor.loss_first) && std::isfinite(stats.actor.loss_last);
  if (!finite) {
    health_ = Status::Diverged("CEM-RL gradient step at TD3 update " + std::to_string(td3_->updates()) +
                               ": critic loss " + NumberText(stats.critic_loss_last) + ", actor loss " +
                               NumberText(stats.actor.loss_last) + " (replay buffer " +
                               std::to_string(replay_->size()) + " transitions)");
  }
}

void RlTrainer::Update() {
  if (!health_.ok()) return;
  if (sac_) return UpdateSac();
  const auto start = std::chrono::steady_clock::now();
  const Td3UpdateStats stats = td3_->Update(*replay_);
  update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  last_critic_loss_ = stats.critic_loss;
  if (stats.actor_updated) last_mean_q_ = -stats.actor_loss;
  // A NaN or infinity in the networks or the data shows in the losses of the same update.
  const bool finite = std::isfinite(stats.critic_loss) && (!stats.actor_updated || std::isfinite(stats.actor_loss));
  if (!finite) {
    health_ = Status::Diverged("TD3 update " + std::to_string(td3_->updates()) + ": critic loss " +
                               NumberText(stats.critic_loss) +
                               (stats.actor_updated ? ", actor loss " + NumberText(stats.actor_loss) : "") +
                               " (replay buffer " + std::to_string(replay_->size()) + " transitions)");
  }
}

void RlTrainer::UpdateSac() {
  const auto start = std::chrono::steady_clock::now();
  const SacUpdateStats stats = sac_->Update(*replay_);
  update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  last_critic_loss_ = stats.critic_loss;
  last_mean_q_ = -stats.actor_loss;
  if (!std::isfinite(stats.critic_loss) || !std::isfinite(stats.actor_loss) || !std::isfinite(stats.alpha)) {
    health_ = Status::Diverged("SAC update " + std::to_string(sac_->updates()) + ": critic loss " +
                               NumberText(stats.critic_loss) + ", actor loss " + NumberText(stats.actor_loss) +
                               ", alpha " + NumberText(stats.alpha) + " (replay buffer " +
                               std::to_string(replay_->size()) + " transitions)");
  }
}

void RlTrainer::SaveTo(TrainerState* state, std::vector<io::CheckpointBlob>* blobs) const {
  if (sac_) sac_->SaveTo(state->mutable_sac());
  else td3_->SaveTo(state->mutable_td3());
  replay_->SaveTo(state->mutable_replay(), blobs);
  personal_->SaveTo(state->mutable_personal());
  io::RngToProto(rl_reset_rng_, state->mutable_rl_reset_rng());
  io::RngToProto(random_action_rng_, state->mutable_random_action_rng());
  io::RngToProto(exploration_rng_, state->mutable_exploration_rng());
  state->set_last_critic_loss(last_critic_loss_);
  state->set_last_mean_q(last_mean_q_);
  state->set_update_seconds(update_seconds_);
  state->set_stored_transitions(stored_transitions_);
}

Status RlTrainer::RestoreFrom(const TrainerState& state, const io::CheckpointContents& contents) {
  if (sac_ && !state.has_sac()) return Status::InvalidArgument("a checkpoint of a TD3 trainer, this one is SAC");
  if (td3_ && !state.has_td3()) return Status::InvalidArgument("a checkpoint of a SAC trainer, this one is TD3");
  if (Status s = sac_ ? sac_->RestoreFrom(state.sac()) : td3_->RestoreFrom(state.td3()); !s.ok()) return s;
  if (Status s = replay_->RestoreFrom(state.replay(), contents); !s.ok()) return s;
  if (Status s = personal_->RestoreFrom(state.personal()); !s.ok()) return s;
  for (auto [proto, rng] : {std::pair{&state.rl_reset_rng(), &rl_reset_rng_},
                            std::pair{&state.random_action_rng(), &random_action_rng_},
                            std::pair{&state.exploration_rng(), &exploration_rng_}}) {
    if (Status s = io::RestoreRng(*proto, rng); !s.ok()) return s;
  }
  last_critic_loss_ = state.last_critic_loss();
  last_mean_q_ = state.last_mean_q();
  update_seconds_ = state.update_seconds();
  stored_transitions_ = state.stored_transitions();
  return Status::OK();
}

SgdMutationOptions SgdMutationOptionsFromConfig(const config::LcerlConfig& lcerl) {
  SgdMutationOptions sgd;
  sgd.steps = lcerl.sgd_steps();
  sgd.batch = lcerl.sgd_batch();
  sgd.lr = lcerl.sgd_lr();
  return sgd;
}

}  // namespace lcerl::learner
