// Walker2d-v4: planar biped (gymnasium/envs/mujoco/walker2d_v4.py).
#include "common/env/tasks/planar_legged.h"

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

class Walker2d final : public PlanarLeggedEnv {
 public:
  using PlanarLeggedEnv::PlanarLeggedEnv;

 private:
  bool IsHealthy() const override { return IsUpright(); }  // no finiteness or state-range check in v4
};

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  const int dim = PlanarLeggedEnv::ObsDim(*model, p);  // before model is moved from
  return std::make_unique<Walker2d>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kWalker2dTask = {&kDefaults, &PlanarLeggedEnv::ObsDim, &Make};

}  // namespace lcerl::env
