#include "learner/sgd_mutation.h"

#include <algorithm>
#include <memory>

#include "common/nn/adam.h"
#include "common/nn/flat_params.h"
#include "common/nn/mlp.h"
#include "learner/td3_losses.h"

namespace lcerl::learner {
namespace {

int Batch(const SgdMutationOptions& options) { return std::max(1, options.batch); }

// The mutation; fill_batch(step, destination) writes the states of step's batch (rows at destination.obs_stride).
template <typename FillBatch>
SgdMutationStats Mutate(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                        const std::vector<float>& critic, const SgdMutationOptions& options, FillBatch fill_batch,
                        std::vector<float>* actor, TwoLaneExecutor* lanes) {
  const int obs_dim = actor_shape.input_dim(), act_dim = actor_shape.output_dim();
  const int stride = obs_dim + act_dim, batch = Batch(options);
  struct Lane {
    std::unique_ptr<nn::Mlp<float>> actor_mlp, critic_mlp;
    std::vector<float> grad, d_q, d_action;
    float loss = 0;
  } lane[2];
  for (int l = 0; l < 2; ++l) {
    const int rows = std::max(1, LaneRows(l, batch));
    lane[l].actor_mlp = std::make_unique<nn::Mlp<float>>(actor_shape, rows);
    lane[l].critic_mlp = std::make_unique<nn::Mlp<float>>(critic_shape, rows);
    lane[l].grad.resize(actor->size());
    lane[l].d_q.resize(rows);
    lane[l].d_action.resize(static_cast<size_t>(rows) * act_dim);
  }
  nn::AdamOptions adam_options;
  adam_options.lr = options.lr;
  nn::Adam adam(nn::ParamCount(actor_shape), adam_options);  // fresh: no moments carried from the RL actor
  std::vector<float> input(static_cast<size_t>(batch) * stride);
  BatchDestination to;
  to.obs = input.data();
  to.obs_stride = stride;
  auto half = [&](int l) {
    Lane& x = lane[l];
    std::fill(x.grad.begin(), x.grad.end(), 0.0f);  // an empty half (batch 1) adds nothing
    if (LaneRows(l, batch) == 0) return void(x.loss = 0);
    x.loss = ActorLossGrad(*x.actor_mlp, actor->data(), *x.critic_mlp, critic.data(),
                           input.data() + static_cast<size_t>(LaneFirstRow(l, batch)) * stride, LaneRows(l, batch),
                           batch, x.grad.data(), x.d_q.data(), x.d_action.data());
  };
  SgdMutationStats stats;
  for (int step = 0; step < options.steps; ++step) {
    fill_batch(step, to);
    if (lanes != nullptr) {
      lanes->Run(half);
    } else {
      half(0);
      half(1);
    }
    const float loss = lane[0].loss + lane[1].loss;
    if (step == 0) stats.loss_first = loss;
    stats.loss_last = loss;
    adam.Step(actor->data(), lane[0].grad.data(), lane[1].grad.data());
  }
  return stats;
}

}  // namespace

SgdMutationStats SgdMutate(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                           const std::vector<float>& critic, const ReplayBuffer& replay,
                           const SgdMutationOptions& options, Rng& rng, std::vector<float>* actor,
                           TwoLaneExecutor* lanes) {
  const int batch = Batch(options);
  auto sample = [&](int, const BatchDestination& to) { replay.SampleInto(rng, batch, to); };
  return Mutate(actor_shape, critic_shape, critic, options, sample, actor, lanes);
}

std::vector<float> SampleSgdStates(const ReplayBuffer& replay, const SgdMutationOptions& options, Rng& rng) {
  const int batch = Batch(options), obs_dim = replay.obs_dim();
  std::vector<float> states(static_cast<size_t>(std::max(0, options.steps)) * batch * obs_dim);
  BatchDestination to;
  to.obs_stride = obs_dim;
  for (int step = 0; step < options.steps; ++step) {
    to.obs = states.data() + static_cast<size_t>(step) * batch * obs_dim;
    replay.SampleInto(rng, batch, to);
  }
  return states;
}

SgdMutationStats SgdMutateOnStates(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                                   const std::vector<float>& critic, const std::vector<float>& states,
                                   const SgdMutationOptions& options, std::vector<float>* actor,
                                   TwoLaneExecutor* lanes) {
  const int batch = Batch(options), obs_dim = actor_shape.input_dim();
  auto copy = [&](int step, const BatchDestination& to) {
    const float* from = states.data() + static_cast<size_t>(step) * batch * obs_dim;
    for (int r = 0; r < batch; ++r)
      std::copy_n(from + static_cast<size_t>(r) * obs_dim, obs_dim, to.obs + static_cast<size_t>(r) * to.obs_stride);
  };
  return Mutate(actor_shape, critic_shape, critic, options, copy, actor, lanes);
}

double MeanQ1(const nn::MlpShape& actor_shape, const std::vector<float>& actor, const nn::MlpShape& critic_shape,
              const std::vector<float>& critic, const std::vector<float>& states) {
  const int obs_dim = actor_shape.input_dim(), act_dim = actor_shape.output_dim();
  const int rows = static_cast<int>(states.size() / obs_dim);
  if (rows == 0) return 0;
  const int stride = obs_dim + act_dim;
  nn::Mlp<float> actor_mlp(actor_shape, rows), critic_mlp(critic_shape, rows);
  const float* actions = actor_mlp.Forward(actor.data(), states.data(), rows, obs_dim);
  std::vector<float> input(static_cast<size_t>(rows) * stride);
  for (int r = 0; r < rows; ++r) {
    std::copy(states.begin() + static_cast<std::ptrdiff_t>(r) * obs_dim,
              states.begin() + static_cast<std::ptrdiff_t>(r + 1) * obs_dim, input.begin() + r * stride);
    std::copy(actions + r * act_dim, actions + (r + 1) * act_dim, input.begin() + r * stride + obs_dim);
  }
  const float* q = critic_mlp.Forward(critic.data(), input.data(), rows, stride);
  double sum = 0;
  for (int r = 0; r < rows; ++r) sum += q[r];
  return sum / rows;
}

}  // namespace lcerl::learner
