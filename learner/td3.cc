#include "learner/td3.h"

#include <cstring>

#include "common/io/checkpoint_file.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/polyak.h"
#include "learner/learner_state.pb.h"
#include "learner/network_state.h"
#include "learner/td3_losses.h"

namespace lcerl::learner {
namespace {

int First(int lane, int n) { return LaneFirstRow(lane, n); }
int Count(int lane, int n) { return LaneRows(lane, n); }

}  // namespace

Td3Options Td3Options::Td3(int obs_dim, int act_dim, float max_action, uint64_t seed) {
  Td3Options o;
  o.obs_dim = obs_dim;
  o.act_dim = act_dim;
  o.max_action = max_action;
  o.seed = seed;
  return o;
}

Td3Options Td3Options::Ddpg(int obs_dim, int act_dim, float max_action, uint64_t seed) {
  Td3Options o = Td3(obs_dim, act_dim, max_action, seed);
  o.num_critics = 1;
  o.policy_noise = 0.0f;
  o.noise_clip = 0.0f;
  o.policy_delay = 1;
  return o;
}

Td3::Td3(const Td3Options& options)
    : options_(options),
      actor_shape_(nn::ActorShape(options.obs_dim, options.act_dim, options.max_action, options.hidden)),
      critic_shape_(nn::CriticShape(options.obs_dim, options.act_dim, options.hidden)),
      input_stride_(options.obs_dim + options.act_dim),
      sample_rng_(Rng::Stream(options.seed, "td3-batch-sampling")),
      noise_rng_{Rng::Stream(options.seed, "td3-target-smoothing", 0),
                 Rng::Stream(options.seed, "td3-target-smoothing", 1)},
      executor_(options.threads) {
  const int batch = options_.batch_size;
  Rng init = Rng::Stream(options_.seed, "td3-init");
  actor_.resize(nn::ParamCount(actor_shape_));
  nn::InitPyTorchDefault(actor_shape_, init, actor_.data());
  actor_target_ = actor_;
  actor_adam_ = std::make_unique<nn::Adam>(actor_.size(), nn::AdamOptions{.lr = options_.actor_lr});
  critics_.resize(options_.num_critics);
  for (TrainedCritic& c : critics_) c.Init(critic_shape_, batch, options_.critic_lr, init);
  const int lane_rows = batch - batch / 2;
  for (Lane& lane : lanes_) {
    lane.actor_mlp = std::make_unique<nn::Mlp<float>>(actor_shape_, lane_rows);
    lane.critic_mlp = std::make_unique<nn::Mlp<float>>(critic_shape_, lane_rows);
    lane.actor_grad.resize(actor_.size());
    lane.d_q.resize(lane_rows);
    lane.d_action.resize(static_cast<size_t>(lane_rows) * options_.act_dim);
  }
  act_mlp_ = std::make_unique<nn::Mlp<float>>(actor_shape_, 1);
  batch_input_.resize(static_cast<size_t>(batch) * input_stride_);
  target_input_.resize(batch_input_.size());
  reward_.resize(batch);
  terminated_.resize(batch);
  normals_.resize(static_cast<size_t>(batch) * options_.act_dim);
  for (auto& q : q_target_) q.resize(batch);
  y_.resize(batch);
}

void Td3::TargetsForRows(int lane_index, int first_row, int rows, const float* target_policy) {
  Lane& lane = lanes_[lane_index];
  const int obs_dim = options_.obs_dim, act_dim = options_.act_dim;
  float* input = target_input_.data() + static_cast<size_t>(first_row) * input_stride_;
  const float* action = lane.actor_mlp->Forward(target_policy, input, rows, input_stride_);
  const bool smoothing = options_.policy_noise > 0.0f;
  const float max_action = options_.max_action;
  for (int r = 0; r < rows; ++r) {
    float* row_action = input + static_cast<size_t>(r) * input_stride_ + obs_dim;
    std::memcpy(row_action, action + static_cast<size_t>(r) * act_dim, sizeof(float) * act_dim);
    if (smoothing) {
      SmoothTargetActions(row_action, normals_.data() + static_cast<size_t>(first_row + r) * act_dim, act_dim,
                          options_.policy_noise * max_action, options_.noise_clip * max_action, max_action);
    }
  }
  for (int k = 0; k < options_.num_critics; ++k) {
    const float* q = lane.critic_mlp->Forward(critics_[k].target.data(), input, rows, input_stride_);
    std::memcpy(q_target_[k].data() + first_row, q, sizeof(float) * rows);
  }
  BootstrapTargets(reward_.data() + first_row, terminated_.data() + first_row, q_target_[0].data() + first_row,
                   options_.num_critics > 1 ? q_target_[1].data() + first_row : nullptr, rows, options_.gamma,
                   y_.data() + first_row);
}

void Td3::CriticStep(int k) { critics_[k].Step(batch_input_.data(), input_stride_, y_.data(), options_.batch_size); }

void Td3::ActorHalf(int lane_index) {
  Lane& lane = lanes_[lane_index];
  const int batch = options_.batch_size;
  const int first = First(lane_index, batch);
  lane.actor_loss = ActorLossGrad(*lane.actor_mlp, actor_.data(), *lane.critic_mlp, critics_[0].params.data(),
                                  batch_input_.data() + static_cast<size_t>(first) * input_stride_,
                                  Count(lane_index, batch), batch, lane.actor_grad.data(), lane.d_q.data(),
                                  lane.d_action.data());
}

void Td3::ApplyActorAndTargets(int lane_index) {
  const float tau = options_.tau;
  if (lane_index == 0) {
    // Half-batch gradients summed in a fixed order inside Adam's pass: the same bits with 1 or 2 threads.
    actor_adam_->Step(actor_.data(), lanes_[0].actor_grad.data(), lanes_[1].actor_grad.data());
    nn::SoftUpdate(actor_.data(), actor_target_.data(), static_cast<int64_t>(actor_.size()), tau);
  } else {
    for (TrainedCritic& c : critics_) nn::SoftUpdate(c.params.data(), c.target.data(), c.params.size(), tau);
  }
}

void Td3::SampleBatch(const ReplayBuffer& buffer) {
  const int batch = options_.batch_size;
  buffer.SampleInto(sample_rng_, batch,
                    CriticInputLayout(batch_input_.data(), target_input_.data(), options_.obs_dim, options_.act_dim,
                                      reward_.data(), terminated_.data()));
}

void Td3::CriticSteps(const float* target_policy) {
  const int batch = options_.batch_size;
  auto targets = [this, batch, target_policy](int lane) {
    const int first = First(lane, batch), rows = Count(lane, batch);
    // Each lane draws the smoothing noise of its own rows from its own stream: no serial section.
    if (options_.policy_noise > 0.0f) {
      float* normals = normals_.data() + static_cast<size_t>(first) * options_.act_dim;
      for (int k = 0; k < rows * options_.act_dim; ++k) normals[k] = static_cast<float>(noise_rng_[lane].Normal());
    }
    TargetsForRows(lane, first, rows, target_policy);
  };
  executor_.Run(targets);
  auto critic_steps = [this](int lane) {
    if (lane < options_.num_critics) CriticStep(lane);
  };
  executor_.Run(critic_steps);
}

Td3UpdateStats Td3::Update(const ReplayBuffer& buffer) {
  SampleBatch(buffer);
  CriticSteps(actor_target_.data());

  Td3UpdateStats stats;
  for (const TrainedCritic& c : critics_) stats.critic_loss += c.loss;
  ++updates_;
  if (updates_ % options_.policy_delay == 0) {
    auto actor_halves = [this](int lane) { ActorHalf(lane); };
    executor_.Run(actor_halves);
    auto apply = [this](int lane) { ApplyActorAndTargets(lane); };
    executor_.Run(apply);
    stats.actor_updated = true;
    stats.actor_loss = lanes_[0].actor_loss + lanes_[1].actor_loss;
  }
  return stats;
}

double Td3::UpdateCritics(const ReplayBuffer& buffer, const float* target_policy) {
  SampleBatch(buffer);
  CriticSteps(target_policy);
  double loss = 0;
  for (const TrainedCritic& c : critics_) loss += c.loss;
  auto polyak = [this](int lane) {
    if (lane < options_.num_critics) {
      TrainedCritic& c = critics_[lane];
      nn::SoftUpdate(c.params.data(), c.target.data(), c.params.size(), options_.tau);
    }
  };
  executor_.Run(polyak);
  ++updates_;
  return loss;
}

void Td3::ComputeTargets(const float* next_obs, const float* reward, const float* terminated,
                         const float* standard_normals, int rows, float* y) {
  const int obs_dim = options_.obs_dim, act_dim = options_.act_dim;
  for (int r = 0; r < rows; ++r) {
    std::memcpy(target_input_.data() + static_cast<size_t>(r) * input_stride_,
                next_obs + static_cast<size_t>(r) * obs_dim, sizeof(float) * obs_dim);
  }
  std::memcpy(reward_.data(), reward, sizeof(float) * rows);
  std::memcpy(terminated_.data(), terminated, sizeof(float) * rows);
  if (standard_normals != nullptr) std::memcpy(normals_.data(), standard_normals, sizeof(float) * rows * act_dim);
  auto targets = [this, rows](int lane) {
    TargetsForRows(lane, First(lane, rows), Count(lane, rows), actor_target_.data());
  };
  executor_.Run(targets);
  std::memcpy(y, y_.data(), sizeof(float) * rows);
}

void Td3::Act(const float* obs, float* action) {
  const float* out = act_mlp_->Forward(actor_.data(), obs, 1, options_.obs_dim);
  std::memcpy(action, out, sizeof(float) * options_.act_dim);
}


void Td3::SaveTo(Td3State* state) const {
  state->Clear();
  state->mutable_actor()->Assign(actor_.begin(), actor_.end());
  state->mutable_actor_target()->Assign(actor_target_.begin(), actor_target_.end());
  SaveAdam(*actor_adam_, state->mutable_actor_adam());
  for (const TrainedCritic& c : critics_) c.SaveTo(state->add_critics());
  io::RngToProto(sample_rng_, state->mutable_sample_rng());
  for (const Rng& r : noise_rng_) io::RngToProto(r, state->add_noise_rng());
  state->set_updates(updates_);
}

Status Td3::RestoreFrom(const Td3State& state) {
  if (state.critics_size() != static_cast<int>(critics_.size()) || state.noise_rng_size() != 2)
    return Status::InvalidArgument("TD3 state has " + std::to_string(state.critics_size()) + " critics, this TD3 " +
                                   std::to_string(critics_.size()));
  if (Status s = RestoreParams(state.actor(), "actor", &actor_); !s.ok()) return s;
  if (Status s = RestoreParams(state.actor_target(), "actor target", &actor_target_); !s.ok()) return s;
  if (Status s = RestoreAdam(state.actor_adam(), "actor Adam", actor_adam_.get()); !s.ok()) return s;
  for (size_t k = 0; k < critics_.size(); ++k)
    if (Status s = critics_[k].RestoreFrom(state.critics(k), "critic " + std::to_string(k + 1)); !s.ok()) return s;
  if (Status s = io::RestoreRng(state.sample_rng(), &sample_rng_); !s.ok()) return s;
  for (int lane = 0; lane < 2; ++lane)
    if (Status s = io::RestoreRng(state.noise_rng(lane), &noise_rng_[lane]); !s.ok()) return s;
  updates_ = state.updates();
  return Status::OK();
}

}  // namespace lcerl::learner
