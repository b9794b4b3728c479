// Swimmer-v4: three-link swimmer in a viscous fluid, never terminates (gymnasium/envs/mujoco/swimmer_v4.py).
#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "Swimmer-v4",
    .model_file = "swimmer.xml",
    .frame_skip = 4,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.0,
    .ctrl_cost_weight = 1e-4,
    .reset_noise_scale = 0.1,
    .qvel_noise = Noise::kUniform,
    .exclude_current_positions = true,
    .accepted_options = kOptExclude | kOptNoise | kOptCtrlWeight | kOptForwardWeight,
};

class Swimmer final : public MujocoEnv {
 public:
  Swimmer(SharedModel model, const TaskParams& p, int obs_dim) : MujocoEnv(std::move(model), p, obs_dim, false) {}

 private:
  void ForwardPosition(double xy[2]) const override {  // the two slider joints
    xy[0] = data_->qpos[0];
    xy[1] = data_->qpos[1];
  }
  void WriteObservation(double* obs) const override {
    const int skip = params_.exclude_current_positions ? 2 : 0;
    for (int i = skip; i < model_->nq; ++i) *obs++ = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) *obs++ = data_->qvel[i];
  }
};

int ObsDim(const mjModel& m, const TaskParams& p) { return m.nq - (p.exclude_current_positions ? 2 : 0) + m.nv; }

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  int dim = ObsDim(*model, p);
  return std::make_unique<Swimmer>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kSwimmerTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
