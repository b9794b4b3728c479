// Hopper-v4: planar one-legged hopper (gymnasium/envs/mujoco/hopper_v4.py).
#include <algorithm>
#include <limits>

#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "Hopper-v4",
    .model_file = "hopper.xml",
    .frame_skip = 4,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.0,
    .ctrl_cost_weight = 1e-3,
    .healthy_reward = 1.0,
    .reset_noise_scale = 5e-3,
    .qvel_noise = Noise::kUniform,
    .terminate_when_unhealthy = true,
    .exclude_current_positions = true,
    .healthy_z_range = {0.7, std::numeric_limits<double>::infinity()},
    .healthy_state_range = {-100.0, 100.0},
    .healthy_angle_range = {-0.2, 0.2},
    .accepted_options = kOptTerminate | kOptExclude | kOptNoise | kOptCtrlWeight | kOptForwardWeight |
                        kOptHealthyReward | kOptHealthyZ | kOptHealthyState | kOptHealthyAngle,
};

class Hopper final : public MujocoEnv {
 public:
  Hopper(SharedModel model, const TaskParams& p, int obs_dim) : MujocoEnv(std::move(model), p, obs_dim, false) {}

 private:
  void ForwardPosition(double xy[2]) const override {
    xy[0] = data_->qpos[0];
    xy[1] = 0.0;
  }
  bool IsHealthy() const override {
    // Every bound is strict. The state checked is state_vector()[2:] = qpos[2:] then all of qvel.
    const Range s = params_.healthy_state_range;
    for (int i = 2; i < model_->nq; ++i)
      if (!(s.low < data_->qpos[i] && data_->qpos[i] < s.high)) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!(s.low < data_->qvel[i] && data_->qvel[i] < s.high)) return false;
    const double z = data_->qpos[1], angle = data_->qpos[2];
    const Range zr = params_.healthy_z_range, ar = params_.healthy_angle_range;
    return zr.low < z && z < zr.high && ar.low < angle && angle < ar.high;
  }
  void WriteObservation(double* obs) const override {
    const int skip = params_.exclude_current_positions ? 1 : 0;
    for (int i = skip; i < model_->nq; ++i) *obs++ = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) *obs++ = std::clamp(data_->qvel[i], -10.0, 10.0);
  }
};

int ObsDim(const mjModel& m, const TaskParams& p) { return m.nq - (p.exclude_current_positions ? 1 : 0) + m.nv; }

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  int dim = ObsDim(*model, p);
  return std::make_unique<Hopper>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kHopperTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
