// Hopper-v4: planar one-legged hopper (gymnasium/envs/mujoco/hopper_v4.py).
#include <limits>

#include "common/env/tasks/planar_legged.h"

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

class Hopper final : public PlanarLeggedEnv {
 public:
  using PlanarLeggedEnv::PlanarLeggedEnv;

 private:
  bool IsHealthy() const override {
    // Every bound is strict. The state checked is state_vector()[2:] = qpos[2:] then all of qvel.
    const Range s = params_.healthy_state_range;
    for (int i = 2; i < model_->nq; ++i)
      if (!(s.low < data_->qpos[i] && data_->qpos[i] < s.high)) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!(s.low < data_->qvel[i] && data_->qvel[i] < s.high)) return false;
    return IsUpright();
  }
};

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  const int dim = PlanarLeggedEnv::ObsDim(*model, p);  // before model is moved from
  return std::make_unique<Hopper>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kHopperTask = {&kDefaults, &PlanarLeggedEnv::ObsDim, &Make};

}  // namespace lcerl::env
