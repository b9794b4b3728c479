// HalfCheetah-v4: planar quadruped-ish runner that never terminates (gymnasium/envs/mujoco/half_cheetah_v4.py).
#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "HalfCheetah-v4",
    .model_file = "half_cheetah.xml",
    .frame_skip = 5,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.0,
    .ctrl_cost_weight = 0.1,
    .reset_noise_scale = 0.1,
    .qvel_noise = Noise::kNormal,
    .exclude_current_positions = true,
    .accepted_options = kOptExclude | kOptNoise | kOptCtrlWeight | kOptForwardWeight,
};

class HalfCheetah final : public MujocoEnv {
 public:
  HalfCheetah(SharedModel model, const TaskParams& p, int obs_dim)
      : MujocoEnv(std::move(model), p, obs_dim, false) {}

 private:
  void ForwardPosition(double xy[2]) const override {
    xy[0] = data_->qpos[0];
    xy[1] = 0.0;
  }
  void WriteObservation(double* obs) const override {
    const int skip = params_.exclude_current_positions ? 1 : 0;
    for (int i = skip; i < model_->nq; ++i) *obs++ = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) *obs++ = data_->qvel[i];
  }
};

int ObsDim(const mjModel& m, const TaskParams& p) { return m.nq - (p.exclude_current_positions ? 1 : 0) + m.nv; }

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  int dim = ObsDim(*model, p);
  return std::make_unique<HalfCheetah>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kHalfCheetahTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
