// The pieces of the TD3 losses (Fujimoto et al. 2018; sfujim/TD3), as free functions on plain arrays so that the
// learner (float) and the gradient checks (double) run the very same code. Each works on a slice of a batch of
// total_rows rows: gradients of slices add up to the gradient of the whole batch.
// Thread-safe as long as the Mlp objects and output arrays differ between concurrent calls.
#pragma once

#include "common/nn/mlp.h"

namespace lcerl::learner {

// Target policy smoothing, in place: a = clip(a + clip(noise_std * n, -noise_clip, noise_clip), -max_action,
// max_action), n the given standard normals (count values each).
template <typename T>
void SmoothTargetActions(T* actions, const T* standard_normals, int count, T noise_std, T noise_clip, T max_action);

// y = r + gamma * (1 - terminated) * min(q1, q2); q2 may be null (DDPG: one critic). Truncation is not
// termination, so truncated transitions (terminated == 0) bootstrap.
template <typename T>
void BootstrapTargets(const T* reward, const T* terminated, const T* q1, const T* q2, int rows, T gamma, T* y);

// Critic loss L = (1/total_rows) sum_r (Q(x_r) - y_r)^2 (F.mse_loss) restricted to the given rows: returns this
// slice's part of L and writes its part of dL/dparams to grad. d_q: rows scratch values.
template <typename T>
T CriticLossGrad(nn::Mlp<T>& critic, const T* params, const T* inputs, int input_stride, const T* y, int rows,
                 int total_rows, T* grad, T* d_q);

// Actor loss L = -(1/total_rows) sum_r Q1(s_r, pi(s_r)) restricted to the given rows. critic_input holds rows x
// (obs_dim + act_dim) with the states in the first obs_dim columns; the action columns are overwritten with
// pi(s). Writes this slice's part of dL/d(actor params) to actor_grad; critic parameters get no gradient.
// d_q: rows scratch values; d_action: rows x act_dim scratch.
template <typename T>
T ActorLossGrad(nn::Mlp<T>& actor, const T* actor_params, nn::Mlp<T>& critic, const T* critic_params,
                T* critic_input, int rows, int total_rows, T* actor_grad, T* d_q, T* d_action);

}  // namespace lcerl::learner
