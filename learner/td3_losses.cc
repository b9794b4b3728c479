#include "learner/td3_losses.h"

#include <algorithm>
#include <cstring>

namespace lcerl::learner {

template <typename T>
void SmoothTargetActions(T* actions, const T* standard_normals, int count, T noise_std, T noise_clip, T max_action) {
  for (int k = 0; k < count; ++k) {
    const T noise = std::clamp(noise_std * standard_normals[k], -noise_clip, noise_clip);
    actions[k] = std::clamp(actions[k] + noise, -max_action, max_action);
  }
}

template <typename T>
void BootstrapTargets(const T* reward, const T* terminated, const T* q1, const T* q2, int rows, T gamma, T* y) {
  for (int r = 0; r < rows; ++r) {
    const T q = q2 != nullptr ? std::min(q1[r], q2[r]) : q1[r];
    y[r] = reward[r] + gamma * (T(1) - terminated[r]) * q;
  }
}

template <typename T>
T CriticLossGrad(nn::Mlp<T>& critic, const T* params, const T* inputs, int input_stride, const T* y, int rows,
                 int total_rows, T* grad, T* d_q) {
  const T* q = critic.Forward(params, inputs, rows, input_stride);
  const T inv_n = T(1) / static_cast<T>(total_rows);
  T loss = 0;
  for (int r = 0; r < rows; ++r) {
    const T error = q[r] - y[r];
    loss += error * error;
    d_q[r] = T(2) * inv_n * error;
  }
  critic.Backward(params, d_q, grad);
  return loss * inv_n;
}

template <typename T>
T ActorLossGrad(nn::Mlp<T>& actor, const T* actor_params, nn::Mlp<T>& critic, const T* critic_params,
                T* critic_input, int rows, int total_rows, T* actor_grad, T* d_q, T* d_action) {
  const int act_dim = actor.shape().output_dim();
  const int obs_dim = actor.shape().input_dim();
  const int stride = obs_dim + act_dim;
  const T* action = actor.Forward(actor_params, critic_input, rows, stride);
  for (int r = 0; r < rows; ++r) {
    std::memcpy(critic_input + static_cast<size_t>(r) * stride + obs_dim, action + static_cast<size_t>(r) * act_dim,
                sizeof(T) * act_dim);
  }
  const T* q = critic.Forward(critic_params, critic_input, rows, stride);
  const T inv_n = T(1) / static_cast<T>(total_rows);
  T loss = 0;
  for (int r = 0; r < rows; ++r) {
    loss -= q[r];
    d_q[r] = -inv_n;
  }
  critic.Backward(critic_params, d_q, nullptr, d_action, obs_dim, act_dim, act_dim);
  actor.Backward(actor_params, d_action, actor_grad);
  return loss * inv_n;
}

#define LCERL_INSTANTIATE(T)                                                                                    \
  template void SmoothTargetActions<T>(T*, const T*, int, T, T, T);                                           \
  template void BootstrapTargets<T>(const T*, const T*, const T*, const T*, int, T, T*);                      \
  template T CriticLossGrad<T>(nn::Mlp<T>&, const T*, const T*, int, const T*, int, int, T*, T*);             \
  template T ActorLossGrad<T>(nn::Mlp<T>&, const T*, nn::Mlp<T>&, const T*, T*, int, int, T*, T*, T*);
LCERL_INSTANTIATE(float)
LCERL_INSTANTIATE(double)
#undef LCERL_INSTANTIATE

}  // namespace lcerl::learner
