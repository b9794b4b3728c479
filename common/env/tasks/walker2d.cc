// Walker2d-v4: planar biped (gymnasium/envs/mujoco/walker2d_v4.py).
#include <algorithm>

#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "Walker2d-v4",
    .model_file = "walker2d.xml",
    .frame_skip = 4,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.0,
    .ctrl_cost_weight = 1e-3,
    .healthy_reward = 1.0,
    .reset_noise_scale = 5e-3,
    .qvel_noise = Noise::kUniform,
    .terminate_when_unhealthy = true,
    .exclude_current_positions = true,
    .healthy_z_range = {0.8, 2.0},
    .healthy_angle_range = {-1.0, 1.0},
    .accepted_options = kOptTerminate | kOptExclude | kOptNoise | kOptCtrlWeight | kOptForwardWeight |
                        kOptHealthyReward | kOptHealthyZ | kOptHealthyAngle,
};

class Walker2d final : public MujocoEnv {
 public:
  Walker2d(SharedModel model, const TaskParams& p, int obs_dim) : MujocoEnv(std::move(model), p, obs_dim, false) {}

 private:
  void ForwardPosition(double xy[2]) const override {
    xy[0] = data_->qpos[0];
    xy[1] = 0.0;
  }
  bool IsHealthy() const override {  // both bounds strict; no finiteness or state-range check in v4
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
  return std::make_unique<Walker2d>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kWalker2dTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
