#include "common/env/mujoco_env.h"

#include <cstring>
#include <limits>

namespace lcerl::env {

MujocoEnv::MujocoEnv(SharedModel model, TaskParams params, int obs_dim, bool post_constraint)
    : model_(model.get()),
      data_(mj_makeData(model.get())),
      params_(std::move(params)),
      shared_model_(std::move(model)),
      post_constraint_(post_constraint) {
  // v4's dt property: opt.timestep * frame_skip, computed the same way so x_velocity rounds the same.
  dt_ = model_->opt.timestep * params_.frame_skip;
  spec_.name = params_.name;
  spec_.obs_dim = obs_dim;
  spec_.action_dim = model_->nu;
  for (int i = 0; i < model_->nu; ++i) {
    bool limited = model_->actuator_ctrllimited[i] != 0;
    spec_.action_low.push_back(limited ? model_->actuator_ctrlrange[2 * i] : -std::numeric_limits<double>::infinity());
    spec_.action_high.push_back(limited ? model_->actuator_ctrlrange[2 * i + 1]
                                        : std::numeric_limits<double>::infinity());
  }
  spec_.max_episode_steps = params_.max_episode_steps;
  spec_.frame_skip = params_.frame_skip;
  spec_.dt = dt_;
  spec_.nq = model_->nq;
  spec_.nv = model_->nv;
  // gym's init_qpos is the qpos of a fresh MjData, i.e. qpos0; init_qvel is zero.
  init_qpos_.assign(model_->qpos0, model_->qpos0 + model_->nq);
}

MujocoEnv::~MujocoEnv() { mj_deleteData(data_); }

void MujocoEnv::Reset(Rng& rng, double* obs) {
  mj_resetData(model_, data_);
  const double s = params_.reset_noise_scale;
  // qpos noise is drawn before qvel noise, as in every v4 reset_model; free-joint quaternions are not renormalised.
  for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = init_qpos_[i] + rng.Uniform(-s, s);
  for (int i = 0; i < model_->nv; ++i)
    data_->qvel[i] = params_.qvel_noise == Noise::kNormal ? s * rng.Normal() : rng.Uniform(-s, s);
  mj_forward(model_, data_);
  elapsed_steps_ = 0;
  WriteObservation(obs);
}

void MujocoEnv::SetState(const double* qpos, const double* qvel, double* obs) {
  std::memcpy(data_->qpos, qpos, sizeof(double) * model_->nq);
  std::memcpy(data_->qvel, qvel, sizeof(double) * model_->nv);
  mj_forward(model_, data_);
  elapsed_steps_ = 0;
  if (obs != nullptr) WriteObservation(obs);
}

StepResult MujocoEnv::Step(const double* action, double* obs) {
  double before[2];
  ForwardPosition(before);
  // Raw action into ctrl: MuJoCo clamps to ctrlrange internally and leaves ctrl as written, as gym relies on.
  std::memcpy(data_->ctrl, action, sizeof(double) * model_->nu);
  for (int k = 0; k < params_.frame_skip; ++k) mj_step(model_, data_);
  if (post_constraint_) mj_rnePostConstraint(model_, data_);
  double after[2];
  ForwardPosition(after);

  StepResult r;
  r.x_position = after[0];
  r.y_position = after[1];
  r.x_velocity = (after[0] - before[0]) / dt_;
  r.y_velocity = (after[1] - before[1]) / dt_;
  const bool healthy = IsHealthy();
  r.terms.forward = params_.forward_reward_weight * r.x_velocity;
  r.terms.control = params_.ctrl_cost_weight * NumpySumOfSquares(action, model_->nu);
  r.terms.contact = ContactCost();
  // v4: healthy_reward = (is_healthy or terminate_when_unhealthy) * healthy_reward, so with the default
  // terminate_when_unhealthy it is paid on every step, the terminating one included (fixed only in v5).
  r.terms.healthy = (healthy || params_.terminate_when_unhealthy) ? params_.healthy_reward : 0.0;
  // Same association as v4: (forward + healthy) - (ctrl [+ contact]).
  const double costs = params_.use_contact_forces ? r.terms.control + r.terms.contact : r.terms.control;
  r.reward = (r.terms.forward + r.terms.healthy) - costs;
  r.terminated = params_.terminate_when_unhealthy && !healthy;
  ++elapsed_steps_;
  r.truncated = elapsed_steps_ >= params_.max_episode_steps;
  WriteObservation(obs);
  return r;
}

double NumpySum(const double* x, int n) {
  if (n < 8) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += x[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = x[j];
    int i = 8;
    for (; i < n - (n % 8); i += 8)
      for (int j = 0; j < 8; ++j) r[j] += x[i + j];
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += x[i];
    return s;
  }
  int half = n / 2;
  half -= half % 8;
  return NumpySum(x, half) + NumpySum(x + half, n - half);
}

double NumpySumOfSquares(const double* x, int n) {
  double squares[256];
  if (n > 256) {  // no task has this many; keep exact semantics without allocating in the common case
    std::vector<double> big(x, x + n);
    for (double& v : big) v *= v;
    return NumpySum(big.data(), n);
  }
  for (int i = 0; i < n; ++i) squares[i] = x[i] * x[i];
  return NumpySum(squares, n);
}

}  // namespace lcerl::env
