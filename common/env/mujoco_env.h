// MujocoEnv: the one mechanism behind every MuJoCo task, Gymnasium v4's MujocoEnv + TimeLimit in C++.
// A task is a small subclass that says where its forward position is, whether its state is healthy, what its
// observation holds and what its contact cost is; everything else (frame skip, reward assembly, the v4
// healthy-reward rule, reset noise, time limit) is here, configured by the task's TaskParams table.
// Internal to common/env. Thread safety: as Env.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "common/env/env.h"
#include "common/env/model_store.h"

namespace lcerl::env {

struct Range {
  double low;
  double high;
};

enum class Noise { kUniform, kNormal };  // qvel reset noise: U(-s, s) or s * N(0, 1)

// Bits of TaskParams::accepted_options: which v4 keywords a task has.
enum OptionBit : uint32_t {
  kOptTerminate = 1u << 0,
  kOptExclude = 1u << 1,
  kOptNoise = 1u << 2,
  kOptCtrlWeight = 1u << 3,
  kOptForwardWeight = 1u << 4,
  kOptHealthyReward = 1u << 5,
  kOptContactForces = 1u << 6,
  kOptContactWeight = 1u << 7,
  kOptContactRange = 1u << 8,
  kOptHealthyZ = 1u << 9,
  kOptHealthyState = 1u << 10,
  kOptHealthyAngle = 1u << 11,
};

// A task's defaults (one table per task) and, after options are applied, an instance's configuration.
struct TaskParams {
  std::string name;        // "Hopper-v4"
  std::string model_file;  // shipped file name, e.g. "hopper.xml"
  int frame_skip = 1;
  int max_episode_steps = 1000;
  double forward_reward_weight = 1.0;
  double ctrl_cost_weight = 0.0;
  double healthy_reward = 0.0;  // 0 for tasks without a health condition
  double contact_cost_weight = 0.0;
  double reset_noise_scale = 0.0;
  Noise qvel_noise = Noise::kUniform;
  bool terminate_when_unhealthy = false;
  bool exclude_current_positions = true;
  bool use_contact_forces = false;
  Range contact_force_range{-1.0, 1.0};
  Range healthy_z_range{0.0, 0.0};
  Range healthy_state_range{0.0, 0.0};
  Range healthy_angle_range{0.0, 0.0};
  uint32_t accepted_options = 0;
};

class MujocoEnv : public Env {
 public:
  ~MujocoEnv() override;
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  using Env::Reset;  // keep Reset(seed, obs) visible beside the override
  const TaskSpec& spec() const final { return spec_; }
  void Reset(Rng& rng, double* obs) final;
  StepResult Step(const double* action, double* obs) final;
  int elapsed_steps() const final { return elapsed_steps_; }
  std::span<const double> qpos() const final { return {data_->qpos, static_cast<size_t>(model_->nq)}; }
  std::span<const double> qvel() const final { return {data_->qvel, static_cast<size_t>(model_->nv)}; }

  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const TaskParams& params() const { return params_; }

  // Sets the physics state as gym's set_state does (qpos, qvel, then mj_forward) and restarts the step count;
  // for tests and alignment checks that need scripted states. Writes the observation if obs != nullptr.
  void SetState(const double* qpos, const double* qvel, double* obs);

  // The task's health condition on the current data (always true for tasks without one). Public for tests.
  virtual bool IsHealthy() const { return true; }

 protected:
  // post_constraint: call mj_rnePostConstraint after the substeps. Only cacc/cfrc_int/cfrc_ext depend on it, so
  // tasks whose observation and reward never read them pass false and save its cost.
  MujocoEnv(SharedModel model, TaskParams params, int obs_dim, bool post_constraint);

  // The forward position (x, y) read from the current data as-is (no mj_forward: v4 reads stale kinematics).
  virtual void ForwardPosition(double xy[2]) const = 0;
  virtual double ContactCost() const { return 0.0; }
  virtual void WriteObservation(double* obs) const = 0;

  const mjModel* model_;
  mjData* data_;
  TaskParams params_;

 private:
  SharedModel shared_model_;  // keeps model_ alive
  TaskSpec spec_;
  bool post_constraint_;
  double dt_;
  std::vector<double> init_qpos_;
  int elapsed_steps_ = 0;
};

// numpy's np.sum(np.square(x)) for a contiguous 1-D array (pairwise with 8 accumulators from n = 8 on), so
// costs round as Gymnasium's do.
double NumpySumOfSquares(const double* x, int n);
double NumpySum(const double* x, int n);

// How the registry builds a task.
struct TaskDefinition {
  const TaskParams* defaults;
  int (*obs_dim)(const mjModel& model, const TaskParams& params);
  std::unique_ptr<MujocoEnv> (*make)(SharedModel model, const TaskParams& params);
};

// One per task, defined in tasks/<task>.cc.
extern const TaskDefinition kAntTask;
extern const TaskDefinition kHalfCheetahTask;
extern const TaskDefinition kHopperTask;
extern const TaskDefinition kHumanoidTask;
extern const TaskDefinition kSwimmerTask;
extern const TaskDefinition kWalker2dTask;

}  // namespace lcerl::env
