// Ant-v4: four-legged robot on a free joint (gymnasium/envs/mujoco/ant_v4.py).
#include <algorithm>
#include <cmath>

#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "Ant-v4",
    .model_file = "ant.xml",
    .frame_skip = 5,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.0,  // not a v4 keyword: Ant's forward reward is x_velocity itself
    .ctrl_cost_weight = 0.5,
    .healthy_reward = 1.0,
    .contact_cost_weight = 5e-4,
    .reset_noise_scale = 0.1,
    .qvel_noise = Noise::kNormal,
    .terminate_when_unhealthy = true,
    .exclude_current_positions = true,
    .use_contact_forces = false,
    .contact_force_range = {-1.0, 1.0},
    .healthy_z_range = {0.2, 1.0},
    .accepted_options = kOptTerminate | kOptExclude | kOptNoise | kOptCtrlWeight | kOptHealthyReward |
                        kOptContactForces | kOptContactWeight | kOptContactRange | kOptHealthyZ,
};

class Ant final : public MujocoEnv {
 public:
  Ant(SharedModel model, const TaskParams& p, int obs_dim)
      : MujocoEnv(std::move(model), p, obs_dim, p.use_contact_forces), torso_(mj_name2id(model_, mjOBJ_BODY, "torso")) {}

 private:
  double ClippedContact(int i) const {
    return std::clamp(data_->cfrc_ext[i], params_.contact_force_range.low, params_.contact_force_range.high);
  }
  void ForwardPosition(double xy[2]) const override {  // body "torso" xpos: stale under RK4, read as v4 does
    xy[0] = data_->xpos[3 * torso_];
    xy[1] = data_->xpos[3 * torso_ + 1];
  }
  bool IsHealthy() const override {  // inclusive z bounds, plus finiteness of the whole state
    for (int i = 0; i < model_->nq; ++i)
      if (!std::isfinite(data_->qpos[i])) return false;
    for (int i = 0; i < model_->nv; ++i)
      if (!std::isfinite(data_->qvel[i])) return false;
    const double z = data_->qpos[2];
    return params_.healthy_z_range.low <= z && z <= params_.healthy_z_range.high;
  }
  double ContactCost() const override {
    if (!params_.use_contact_forces) return 0.0;
    const int n = 6 * model_->nbody;
    double clipped[6 * 64];
    for (int i = 0; i < n && i < 6 * 64; ++i) clipped[i] = ClippedContact(i);
    return params_.contact_cost_weight * NumpySumOfSquares(clipped, n);
  }
  void WriteObservation(double* obs) const override {
    const int skip = params_.exclude_current_positions ? 2 : 0;
    for (int i = skip; i < model_->nq; ++i) *obs++ = data_->qpos[i];
    for (int i = 0; i < model_->nv; ++i) *obs++ = data_->qvel[i];
    if (params_.use_contact_forces)
      for (int i = 0; i < 6 * model_->nbody; ++i) *obs++ = ClippedContact(i);
  }

  int torso_;
};

int ObsDim(const mjModel& m, const TaskParams& p) {
  return m.nq - (p.exclude_current_positions ? 2 : 0) + m.nv + (p.use_contact_forces ? 6 * m.nbody : 0);
}

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  if (mj_name2id(model.get(), mjOBJ_BODY, "torso") < 0 || model->nbody > 64) return nullptr;
  int dim = ObsDim(*model, p);
  return std::make_unique<Ant>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kAntTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
