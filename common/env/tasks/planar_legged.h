// PlanarLeggedEnv: what Hopper-v4 and Walker2d-v4 share (gymnasium hopper_v4.py / walker2d_v4.py): forward
// position qpos[0], observation qpos[1:] (or all of qpos) then clip(qvel, -10, 10), and the upright check on
// height qpos[1] and angle qpos[2] with strict bounds. Each task adds its own defaults and, for Hopper, its
// state-range check.
#pragma once

#include <algorithm>

#include "common/env/mujoco_env.h"

namespace lcerl::env {

class PlanarLeggedEnv : public MujocoEnv {
 public:
  PlanarLeggedEnv(SharedModel model, const TaskParams& p, int obs_dim) : MujocoEnv(std::move(model), p, obs_dim, false) {}

  static int ObsDim(const mjModel& m, const TaskParams& p) { return m.nq - (p.exclude_current_positions ? 1 : 0) + m.nv; }

 protected:
  void ForwardPosition(double xy[2]) const override {
    xy[0] = data_->qpos[0];
    xy[1] = 0.0;
  }
  bool IsUpright() const {  // both bounds strict in v4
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

}  // namespace lcerl::env
