#include "learner/sac_losses.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace lcerl::learner {
namespace {

template <typename T>
T Softplus(T x) {
  return x > T(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

// One coordinate of a sample: u, tanh(u) and its part of log pi.
template <typename T>
struct Coordinate {
  T std, u, tanh_u, log_prob;
  bool log_std_inside;  // the clamp passes the gradient
};

template <typename T>
Coordinate<T> SampleCoordinate(T mean, T raw_log_std, T normal, const SquashedGaussian& policy) {
  const T lo = static_cast<T>(policy.log_std_min), hi = static_cast<T>(policy.log_std_max);
  const T log_std = std::clamp(raw_log_std, lo, hi);
  Coordinate<T> c;
  c.log_std_inside = raw_log_std >= lo && raw_log_std <= hi;
  c.std = std::exp(log_std);
  c.u = mean + c.std * normal;
  c.tanh_u = std::tanh(c.u);
  const T log_one_minus_tanh2 = T(2) * (std::numbers::ln2_v<T> - c.u - Softplus(T(-2) * c.u));
  c.log_prob = T(-0.5) * normal * normal - T(0.5) * std::log(T(2) * std::numbers::pi_v<T>) - log_std -
               std::log(static_cast<T>(policy.max_action)) - log_one_minus_tanh2;
  return c;
}

}  // namespace

template <typename T>
void SampleSquashedGaussian(const T* head, const T* normals, int rows, int act_dim, const SquashedGaussian& policy,
                            T* action, int action_stride, T* log_prob) {
  const T max_action = static_cast<T>(policy.max_action);
  for (int r = 0; r < rows; ++r) {
    const T* row = head + static_cast<size_t>(r) * 2 * act_dim;
    T* out = action + static_cast<size_t>(r) * action_stride;
    T sum = 0;
    for (int k = 0; k < act_dim; ++k) {
      const Coordinate<T> c = SampleCoordinate(row[k], row[act_dim + k], normals[static_cast<size_t>(r) * act_dim + k],
                                               policy);
      out[k] = max_action * c.tanh_u;
      sum += c.log_prob;
    }
    log_prob[r] = sum;
  }
}

template <typename T>
void SquashedGaussianMean(const T* head, int rows, int act_dim, const SquashedGaussian& policy, T* action,
                          int action_stride) {
  const T max_action = static_cast<T>(policy.max_action);
  for (int r = 0; r < rows; ++r) {
    const T* row = head + static_cast<size_t>(r) * 2 * act_dim;
    T* out = action + static_cast<size_t>(r) * action_stride;
    for (int k = 0; k < act_dim; ++k) out[k] = max_action * std::tanh(row[k]);
  }
}

template <typename T>
void SoftBootstrapTargets(const T* reward, const T* terminated, const T* q1, const T* q2, const T* log_prob, int rows,
                          T gamma, T alpha, T* y) {
  for (int r = 0; r < rows; ++r)
    y[r] = reward[r] + gamma * (T(1) - terminated[r]) * (std::min(q1[r], q2[r]) - alpha * log_prob[r]);
}

template <typename T>
T SacActorLossGrad(nn::Mlp<T>& actor, const T* actor_params, nn::Mlp<T>& critic1, const T* critic1_params,
                   nn::Mlp<T>& critic2, const T* critic2_params, T* critic_input, const T* normals, int rows,
                   int total_rows, T alpha, const SquashedGaussian& policy, T* actor_grad,
                   const SacActorScratch<T>& scratch, T* log_prob_sum) {
  const int obs_dim = actor.shape().input_dim();
  const int act_dim = actor.shape().output_dim() / 2;
  const int stride = obs_dim + act_dim;
  const T* head = actor.Forward(actor_params, critic_input, rows, stride);
  SampleSquashedGaussian(head, normals, rows, act_dim, policy, critic_input + obs_dim, stride, scratch.log_prob);
  const T* q1 = critic1.Forward(critic1_params, critic_input, rows, stride);
  const T* q2 = critic2.Forward(critic2_params, critic_input, rows, stride);
  const T inv_n = T(1) / static_cast<T>(total_rows);
  T loss = 0, log_probs = 0;
  for (int r = 0; r < rows; ++r) {
    const bool first = q1[r] <= q2[r];  // the gradient of min flows into the smaller critic (a tie, all to Q1)
    loss += alpha * scratch.log_prob[r] - (first ? q1[r] : q2[r]);
    log_probs += scratch.log_prob[r];
    scratch.d_q1[r] = first ? -inv_n : T(0);
    scratch.d_q2[r] = first ? T(0) : -inv_n;
  }
  critic1.Backward(critic1_params, scratch.d_q1, nullptr, scratch.d_action1, obs_dim, act_dim, act_dim);
  critic2.Backward(critic2_params, scratch.d_q2, nullptr, scratch.d_action2, obs_dim, act_dim, act_dim);
  const T max_action = static_cast<T>(policy.max_action);
  for (int r = 0; r < rows; ++r) {
    const T* row = head + static_cast<size_t>(r) * 2 * act_dim;
    T* d_row = scratch.d_head + static_cast<size_t>(r) * 2 * act_dim;
    for (int k = 0; k < act_dim; ++k) {
      const size_t at = static_cast<size_t>(r) * act_dim + k;
      const Coordinate<T> c = SampleCoordinate(row[k], row[act_dim + k], normals[at], policy);
      const T d_action = scratch.d_action1[at] + scratch.d_action2[at];
      // d log pi / du = 2 tanh(u); d log pi / d log_std = -1 besides the path through u = mean + std n.
      const T d_u = d_action * max_action * (T(1) - c.tanh_u * c.tanh_u) + alpha * inv_n * T(2) * c.tanh_u;
      d_row[k] = d_u;
      d_row[act_dim + k] = c.log_std_inside ? d_u * c.std * normals[at] - alpha * inv_n : T(0);
    }
  }
  actor.Backward(actor_params, scratch.d_head, actor_grad);
  *log_prob_sum = log_probs;
  return loss * inv_n;
}

#define LCERL_INSTANTIATE(T)                                                                                     \
  template void SampleSquashedGaussian<T>(const T*, const T*, int, int, const SquashedGaussian&, T*, int, T*);  \
  template void SquashedGaussianMean<T>(const T*, int, int, const SquashedGaussian&, T*, int);                 \
  template void SoftBootstrapTargets<T>(const T*, const T*, const T*, const T*, const T*, int, T, T, T*);      \
  template T SacActorLossGrad<T>(nn::Mlp<T>&, const T*, nn::Mlp<T>&, const T*, nn::Mlp<T>&, const T*, T*,      \
                                 const T*, int, int, T, const SquashedGaussian&, T*, const SacActorScratch<T>&, \
                                 T*);
LCERL_INSTANTIATE(float)
LCERL_INSTANTIATE(double)
#undef LCERL_INSTANTIATE

}  // namespace lcerl::learner
