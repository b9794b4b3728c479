// Humanoid-v4: 3-D biped on a free joint (gymnasium/envs/mujoco/humanoid_v4.py).
#include <cstring>

#include "common/env/mujoco_env.h"

namespace lcerl::env {
namespace {

const TaskParams kDefaults = {
    .name = "Humanoid-v4",
    .model_file = "humanoid.xml",
    .frame_skip = 5,
    .max_episode_steps = 1000,
    .forward_reward_weight = 1.25,
    .ctrl_cost_weight = 0.1,
    .healthy_reward = 5.0,
    .reset_noise_scale = 1e-2,
    .qvel_noise = Noise::kUniform,
    .terminate_when_unhealthy = true,
    .exclude_current_positions = true,
    .healthy_z_range = {1.0, 2.0},
    // v4 has no contact cost (v3 had one; the v4 docs still mention it, the code does not).
    .accepted_options = kOptTerminate | kOptExclude | kOptNoise | kOptCtrlWeight | kOptForwardWeight |
                        kOptHealthyReward | kOptHealthyZ,
};

class Humanoid final : public MujocoEnv {
 public:
  // Post-constraint pass always: cfrc_ext is part of the observation.
  Humanoid(SharedModel model, const TaskParams& p, int obs_dim) : MujocoEnv(std::move(model), p, obs_dim, true) {
    total_mass_ = NumpySum(model_->body_mass, model_->nbody);
  }

 private:
  void ForwardPosition(double xy[2]) const override {
    // v4 mass_center: sum(body_mass * xipos, axis=0) / sum(body_mass), an axis-0 numpy reduction (sequential).
    double x = 0.0, y = 0.0;
    for (int b = 0; b < model_->nbody; ++b) {
      x += model_->body_mass[b] * data_->xipos[3 * b];
      y += model_->body_mass[b] * data_->xipos[3 * b + 1];
    }
    xy[0] = x / total_mass_;
    xy[1] = y / total_mass_;
  }
  bool IsHealthy() const override {  // strict bounds on the root height
    const double z = data_->qpos[2];
    return params_.healthy_z_range.low < z && z < params_.healthy_z_range.high;
  }
  void WriteObservation(double* obs) const override {
    auto put = [&obs](const double* src, int n) {
      std::memcpy(obs, src, sizeof(double) * n);
      obs += n;
    };
    const int skip = params_.exclude_current_positions ? 2 : 0;
    put(data_->qpos + skip, model_->nq - skip);
    put(data_->qvel, model_->nv);
    put(data_->cinert, 10 * model_->nbody);
    put(data_->cvel, 6 * model_->nbody);
    put(data_->qfrc_actuator, model_->nv);
    put(data_->cfrc_ext, 6 * model_->nbody);
  }

  double total_mass_;
};

int ObsDim(const mjModel& m, const TaskParams& p) {
  return m.nq - (p.exclude_current_positions ? 2 : 0) + m.nv + 10 * m.nbody + 6 * m.nbody + m.nv + 6 * m.nbody;
}

std::unique_ptr<MujocoEnv> Make(SharedModel model, const TaskParams& p) {
  int dim = ObsDim(*model, p);
  return std::make_unique<Humanoid>(std::move(model), p, dim);
}

}  // namespace

const TaskDefinition kHumanoidTask = {&kDefaults, &ObsDim, &Make};

}  // namespace lcerl::env
