#include "learner/sac.h"

#include <algorithm>
#include <cstring>

#include "common/io/checkpoint_file.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/polyak.h"
#include "common/util/text.h"
#include "learner/learner_state.pb.h"
#include "learner/network_state.h"

namespace lcerl::learner {
namespace {

int First(int lane, int n) { return LaneFirstRow(lane, n); }
int Count(int lane, int n) { return LaneRows(lane, n); }

// obs -> hidden -> [mean | log_std], linear.
nn::MlpShape ActorShape(int obs_dim, int act_dim, const std::vector<int>& hidden) {
  nn::MlpShape shape;
  shape.sizes.push_back(obs_dim);
  shape.sizes.insert(shape.sizes.end(), hidden.begin(), hidden.end());
  shape.sizes.push_back(2 * act_dim);
  shape.output = nn::OutputActivation::kLinear;
  return shape;
}

}  // namespace

Sac::Sac(const SacOptions& options)
    : options_(options),
      policy_{options.max_action, options.log_std_min, options.log_std_max},
      actor_shape_(ActorShape(options.obs_dim, options.act_dim, options.hidden)),
      critic_shape_(nn::CriticShape(options.obs_dim, options.act_dim, options.hidden)),
      input_stride_(options.obs_dim + options.act_dim),
      log_alpha_(static_cast<float>(std::log(options.initial_alpha))),
      sample_rng_(Rng::Stream(options.seed, "sac-batch-sampling")),
      noise_rng_{Rng::Stream(options.seed, "sac-policy-noise", 0), Rng::Stream(options.seed, "sac-policy-noise", 1)},
      executor_(options.threads) {
  const int batch = options_.batch_size;
  Rng init = Rng::Stream(options_.seed, "sac-init");
  actor_.resize(nn::ParamCount(actor_shape_));
  nn::InitPyTorchDefault(actor_shape_, init, actor_.data());
  actor_adam_ = std::make_unique<nn::Adam>(actor_.size(), nn::AdamOptions{.lr = options_.actor_lr});
  alpha_adam_ = std::make_unique<nn::Adam>(1, nn::AdamOptions{.lr = options_.alpha_lr});
  for (TrainedCritic& c : critics_) c.Init(critic_shape_, batch, options_.critic_lr, init);
  const int lane_rows = batch - batch / 2;
  const size_t lane_actions = static_cast<size_t>(lane_rows) * options_.act_dim;
  for (Lane& lane : lanes_) {
    lane.actor_mlp = std::make_unique<nn::Mlp<float>>(actor_shape_, lane_rows);
    for (auto& critic : lane.critic_mlp) critic = std::make_unique<nn::Mlp<float>>(critic_shape_, lane_rows);
    lane.actor_grad.resize(actor_.size());
    lane.log_prob.resize(lane_rows);
    lane.d_q1.resize(lane_rows);
    lane.d_q2.resize(lane_rows);
    lane.d_action1.resize(lane_actions);
    lane.d_action2.resize(lane_actions);
    lane.d_head.resize(2 * lane_actions);
  }
  act_mlp_ = std::make_unique<nn::Mlp<float>>(actor_shape_, 1);
  act_normals_.resize(options_.act_dim);
  act_log_prob_.resize(1);
  batch_input_.resize(static_cast<size_t>(batch) * input_stride_);
  target_input_.resize(batch_input_.size());
  reward_.resize(batch);
  terminated_.resize(batch);
  next_normals_.resize(static_cast<size_t>(batch) * options_.act_dim);
  actor_normals_.resize(next_normals_.size());
  next_log_prob_.resize(batch);
  for (auto& q : q_target_) q.resize(batch);
  y_.resize(batch);
}

void Sac::DrawNormals(int lane, float* normals, int rows) {
  for (int k = 0; k < rows * options_.act_dim; ++k) normals[k] = static_cast<float>(noise_rng_[lane].Normal());
}

void Sac::TargetsForRows(int lane_index, int first_row, int rows) {
  Lane& lane = lanes_[lane_index];
  const int act_dim = options_.act_dim;
  float* input = target_input_.data() + static_cast<size_t>(first_row) * input_stride_;
  const float* head = lane.actor_mlp->Forward(actor_.data(), input, rows, input_stride_);
  SampleSquashedGaussian(head, next_normals_.data() + static_cast<size_t>(first_row) * act_dim, rows, act_dim, policy_,
                         input + options_.obs_dim, input_stride_, next_log_prob_.data() + first_row);
  for (int k = 0; k < 2; ++k) {
    const float* q = lane.critic_mlp[k]->Forward(critics_[k].target.data(), input, rows, input_stride_);
    std::memcpy(q_target_[k].data() + first_row, q, sizeof(float) * rows);
  }
  SoftBootstrapTargets(reward_.data() + first_row, terminated_.data() + first_row, q_target_[0].data() + first_row,
                       q_target_[1].data() + first_row, next_log_prob_.data() + first_row, rows, options_.gamma,
                       std::exp(log_alpha_), y_.data() + first_row);
}

void Sac::CriticStep(int k) { critics_[k].Step(batch_input_.data(), input_stride_, y_.data(), options_.batch_size); }

void Sac::ActorHalf(int lane_index) {
  Lane& lane = lanes_[lane_index];
  const int batch = options_.batch_size;
  const int first = First(lane_index, batch);
  const SacActorScratch<float> scratch{lane.log_prob.data(),  lane.d_q1.data(),      lane.d_q2.data(),
                                       lane.d_action1.data(), lane.d_action2.data(), lane.d_head.data()};
  float log_prob_sum = 0;
  lane.actor_loss = SacActorLossGrad(
      *lane.actor_mlp, actor_.data(), *lane.critic_mlp[0], critics_[0].params.data(), *lane.critic_mlp[1],
      critics_[1].params.data(), batch_input_.data() + static_cast<size_t>(first) * input_stride_,
      actor_normals_.data() + static_cast<size_t>(first) * options_.act_dim, Count(lane_index, batch), batch,
      std::exp(log_alpha_), policy_, lane.actor_grad.data(), scratch, &log_prob_sum);
  lane.log_prob_sum = log_prob_sum;
}

void Sac::ApplyActorTemperatureAndTargets(int lane_index) {
  if (lane_index == 0) {
    // Half-batch gradients summed in a fixed order inside Adam's pass: the same bits with 1 or 2 threads.
    actor_adam_->Step(actor_.data(), lanes_[0].actor_grad.data(), lanes_[1].actor_grad.data());
    if (options_.auto_alpha) {
      alpha_grad_ = TemperatureGrad(static_cast<float>(lanes_[0].log_prob_sum + lanes_[1].log_prob_sum),
                                    options_.batch_size, static_cast<float>(options_.TargetEntropy()));
      alpha_adam_->Step(&log_alpha_, &alpha_grad_);
    }
  } else {
    for (TrainedCritic& c : critics_) nn::SoftUpdate(c.params.data(), c.target.data(), c.params.size(), options_.tau);
  }
}

SacUpdateStats Sac::Update(const ReplayBuffer& buffer) {
  const int batch = options_.batch_size;
  buffer.SampleInto(sample_rng_, batch,
                    CriticInputLayout(batch_input_.data(), target_input_.data(), options_.obs_dim, options_.act_dim,
                                      reward_.data(), terminated_.data()));

  auto targets = [this, batch](int lane) {
    const int first = First(lane, batch), rows = Count(lane, batch);
    // Each lane draws the noise of its own rows from its own stream, next actions' first: no serial section.
    const size_t at = static_cast<size_t>(first) * options_.act_dim;
    DrawNormals(lane, next_normals_.data() + at, rows);
    DrawNormals(lane, actor_normals_.data() + at, rows);
    TargetsForRows(lane, first, rows);
  };
  executor_.Run(targets);
  auto critic_steps = [this](int lane) { CriticStep(lane); };
  executor_.Run(critic_steps);
  auto actor_halves = [this](int lane) { ActorHalf(lane); };
  executor_.Run(actor_halves);
  auto apply = [this](int lane) { ApplyActorTemperatureAndTargets(lane); };
  executor_.Run(apply);
  ++updates_;

  SacUpdateStats stats;
  stats.critic_loss = critics_[0].loss + critics_[1].loss;
  stats.actor_loss = lanes_[0].actor_loss + lanes_[1].actor_loss;
  stats.entropy = -(lanes_[0].log_prob_sum + lanes_[1].log_prob_sum) / batch;
  stats.alpha = alpha();
  return stats;
}

void Sac::Act(const float* obs, float* action) {
  const float* head = act_mlp_->Forward(actor_.data(), obs, 1, options_.obs_dim);
  SquashedGaussianMean(head, 1, options_.act_dim, policy_, action, options_.act_dim);
}

void Sac::SampleAction(const float* obs, Rng& rng, float* action) {
  for (float& n : act_normals_) n = static_cast<float>(rng.Normal());
  const float* head = act_mlp_->Forward(actor_.data(), obs, 1, options_.obs_dim);
  SampleSquashedGaussian(head, act_normals_.data(), 1, options_.act_dim, policy_, action, options_.act_dim,
                         act_log_prob_.data());
}

void Sac::DeterministicActor(nn::MlpShape* shape, std::vector<float>* params) const {
  const int act_dim = options_.act_dim;
  *shape = nn::ActorShape(options_.obs_dim, act_dim, options_.max_action, options_.hidden);
  params->resize(nn::ParamCount(*shape));
  const std::vector<nn::LayerOffsets> from = nn::ComputeLayerOffsets(actor_shape_);
  const std::vector<nn::LayerOffsets> to = nn::ComputeLayerOffsets(*shape);
  const int last = shape->num_layers() - 1;
  // Every layer but the last is the same; the last keeps outputs 0..act_dim-1 (the means) of its 2 act_dim.
  std::copy(actor_.begin(), actor_.begin() + from[last].weight, params->begin());
  const int in = shape->sizes[last];
  for (int i = 0; i < in; ++i)
    for (int o = 0; o < act_dim; ++o)
      (*params)[to[last].weight + static_cast<int64_t>(i) * act_dim + o] =
          actor_[from[last].weight + static_cast<int64_t>(i) * 2 * act_dim + o];
  for (int o = 0; o < act_dim; ++o) (*params)[to[last].bias + o] = actor_[from[last].bias + o];
}

void Sac::SaveTo(SacState* state) const {
  state->Clear();
  state->mutable_actor()->Assign(actor_.begin(), actor_.end());
  SaveAdam(*actor_adam_, state->mutable_actor_adam());
  for (const TrainedCritic& c : critics_) c.SaveTo(state->add_critics());
  state->set_log_alpha(log_alpha_);
  SaveAdam(*alpha_adam_, state->mutable_alpha_adam());
  io::RngToProto(sample_rng_, state->mutable_sample_rng());
  for (const Rng& r : noise_rng_) io::RngToProto(r, state->add_noise_rng());
  state->set_updates(updates_);
}

Status Sac::RestoreFrom(const SacState& state) {
  if (state.critics_size() != 2 || state.noise_rng_size() != 2)
    return Status::InvalidArgument("SAC state has " + std::to_string(state.critics_size()) + " critics and " +
                                   std::to_string(state.noise_rng_size()) + " noise streams, SAC has 2 of each");
  if (!std::isfinite(state.log_alpha()))
    return Status::Corruption("SAC state: log_alpha is " + NumberText(state.log_alpha()));
  if (Status s = RestoreParams(state.actor(), "actor", &actor_); !s.ok()) return s;
  if (Status s = RestoreAdam(state.actor_adam(), "actor Adam", actor_adam_.get()); !s.ok()) return s;
  for (int k = 0; k < 2; ++k)
    if (Status s = critics_[k].RestoreFrom(state.critics(k), "critic " + std::to_string(k + 1)); !s.ok()) return s;
  if (Status s = RestoreAdam(state.alpha_adam(), "temperature Adam", alpha_adam_.get()); !s.ok()) return s;
  log_alpha_ = state.log_alpha();
  if (Status s = io::RestoreRng(state.sample_rng(), &sample_rng_); !s.ok()) return s;
  for (int lane = 0; lane < 2; ++lane)
    if (Status s = io::RestoreRng(state.noise_rng(lane), &noise_rng_[lane]); !s.ok()) return s;
  updates_ = state.updates();
  return Status::OK();
}

}  // namespace lcerl::learner
