#include "learner/sgd_mutation.h"

#include <algorithm>

#include "common/nn/adam.h"
#include "common/nn/flat_params.h"
#include "common/nn/mlp.h"
#include "learner/td3_losses.h"

namespace lcerl::learner {

SgdMutationStats SgdMutate(const nn::MlpShape& actor_shape, const nn::MlpShape& critic_shape,
                           const std::vector<float>& critic, const ReplayBuffer& replay,
                           const SgdMutationOptions& options, Rng& rng, std::vector<float>* actor) {
  const int obs_dim = actor_shape.input_dim(), act_dim = actor_shape.output_dim();
  const int stride = obs_dim + act_dim, batch = std::max(1, options.batch);
  nn::Mlp<float> actor_mlp(actor_shape, batch), critic_mlp(critic_shape, batch);
  nn::AdamOptions adam_options;
  adam_options.lr = options.lr;
  nn::Adam adam(nn::ParamCount(actor_shape), adam_options);  // fresh: no moments carried from the RL actor
  std::vector<float> input(static_cast<size_t>(batch) * stride), grad(actor->size()), d_q(batch),
      d_action(static_cast<size_t>(batch) * act_dim);
  BatchDestination to;
  to.obs = input.data();
  to.obs_stride = stride;
  SgdMutationStats stats;
  for (int step = 0; step < options.steps; ++step) {
    replay.SampleInto(rng, batch, to);
    const float loss = ActorLossGrad(actor_mlp, actor->data(), critic_mlp, critic.data(), input.data(), batch, batch,
                                     grad.data(), d_q.data(), d_action.data());
    if (step == 0) stats.loss_first = loss;
    stats.loss_last = loss;
    adam.Step(actor->data(), grad.data());
  }
  return stats;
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
