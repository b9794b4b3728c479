// The pieces of the SAC losses (Haarnoja et al. 2018, "Soft Actor-Critic Algorithms and Applications", section 5
// and appendix C), as free functions on plain arrays so that the learner (float) and the gradient checks (double)
// run the very same code, like td3_losses.h. The critics' loss is TD3's (CriticLossGrad, an MSE). Each function
// works on a slice of a batch of total_rows rows: gradients of slices add up to the gradient of the whole batch.
//
// The policy is a squashed Gaussian. The actor network's output row is its head [mean (act_dim) | log_std
// (act_dim)]; log_std is clamped to [log_std_min, log_std_max] (no gradient outside it, as torch.clamp);
// u = mean + exp(log_std) n for standard normals n (the reparameterisation); the action is max_action tanh(u), and
//   log pi(a|s) = sum_k [ -n_k^2 / 2 - log(2 pi) / 2 - log_std_k - log(max_action (1 - tanh(u_k)^2)) ]
// with log(1 - tanh(u)^2) computed as 2 (log 2 - u - softplus(-2u)), which stays finite where tanh(u) rounds to 1.
// [C] The max_action term (pranz24/pytorch-soft-actor-critic's action_scale) makes log pi a density over the
// env's actions, the space the target entropy -|A| is stated in; it is a constant, so it moves only the
// temperature.
// Thread-safe as long as the Mlp objects and output arrays differ between concurrent calls.
#pragma once

#include "common/nn/mlp.h"

namespace lcerl::learner {

struct SquashedGaussian {
  float max_action = 1.0f;
  float log_std_min = -20.0f;
  float log_std_max = 2.0f;
};

// Samples of the policy for rows head rows (rows x 2 act_dim): action row r at action + r * action_stride (act_dim
// values), log pi of it in log_prob[r]. normals: rows x act_dim.
template <typename T>
void SampleSquashedGaussian(const T* head, const T* normals, int rows, int act_dim, const SquashedGaussian& policy,
                            T* action, int action_stride, T* log_prob);

// The deterministic action max_action tanh(mean) of each head row (evaluation's action; SAC's test-time policy).
template <typename T>
void SquashedGaussianMean(const T* head, int rows, int act_dim, const SquashedGaussian& policy, T* action,
                          int action_stride);

// The soft targets y = r + gamma (1 - terminated) (min(q1, q2) - alpha log_prob) (truncation is not
// termination: truncated transitions bootstrap).
template <typename T>
void SoftBootstrapTargets(const T* reward, const T* terminated, const T* q1, const T* q2, const T* log_prob, int rows,
                          T gamma, T alpha, T* y);

// Scratch arrays of the actor loss for `rows` rows: log_prob, d_q1, d_q2 (rows each), d_action1, d_action2
// (rows x act_dim each), d_head (rows x 2 act_dim).
template <typename T>
struct SacActorScratch {
  T *log_prob, *d_q1, *d_q2, *d_action1, *d_action2, *d_head;
};

// The actor loss L = (1/total_rows) sum_r (alpha log pi(a_r|s_r) - min(Q1, Q2)(s_r, a_r)) restricted to the given
// rows, a_r the reparameterised sample of pi(s_r) with these normals (rows x act_dim). critic_input holds rows x
// (obs_dim + act_dim) with the states in the first obs_dim columns; the action columns are overwritten with a_r.
// Writes this slice's part of dL/d(actor params) to actor_grad (the critics get no gradient) and the slice's sum of
// log pi to *log_prob_sum (the temperature's loss needs it). Returns this slice's part of L. critic1 and critic2
// must be different Mlp objects (both forward passes are kept for the backward ones).
template <typename T>
T SacActorLossGrad(nn::Mlp<T>& actor, const T* actor_params, nn::Mlp<T>& critic1, const T* critic1_params,
                   nn::Mlp<T>& critic2, const T* critic2_params, T* critic_input, const T* normals, int rows,
                   int total_rows, T alpha, const SquashedGaussian& policy, T* actor_grad,
                   const SacActorScratch<T>& scratch, T* log_prob_sum);

// The temperature's loss L(log alpha) = -log alpha * (mean log pi + target_entropy) (log pi held fixed): its
// derivative with respect to log alpha.
template <typename T>
T TemperatureGrad(T log_prob_sum, int total_rows, T target_entropy) {
  return -(log_prob_sum / static_cast<T>(total_rows) + target_entropy);
}

}  // namespace lcerl::learner
