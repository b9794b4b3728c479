// Env: one instance of a continuous-control task (Gymnasium-v4 semantics, see docs/envs.md).
// The task's description (TaskSpec) is data; an instance owns only its mutable state (for MuJoCo tasks, one mjData
// over a model shared read-only by every instance of the task). Episodes end by termination (the task's own
// condition) or truncation (spec().max_episode_steps reached, with terminated == false), as gym's TimeLimit does.
// Thread safety: const methods may be called concurrently; everything else needs external synchronisation.
// Different instances may be used from different threads without any locking.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/rng/rng.h"

namespace lcerl::env {

// What a caller needs to know to drive a task, without touching it.
struct TaskSpec {
  std::string name;                 // registered name, e.g. "Hopper-v4"
  int obs_dim = 0;                  // length of an observation (float64)
  int action_dim = 0;               // length of an action
  std::vector<double> action_low;   // [action_dim] lower bounds (the model's ctrlrange)
  std::vector<double> action_high;  // [action_dim] upper bounds
  int max_episode_steps = 0;        // time limit: the step that reaches it is truncated
  int frame_skip = 1;               // physics substeps per env step
  double dt = 0.0;                  // seconds of simulated time per env step (timestep * frame_skip)
  int nq = 0;                       // generalised position size of the exported state (0: no physics state)
  int nv = 0;                       // generalised velocity size of the exported state
};

// The named parts of a reward: reward = forward + healthy - control - contact.
struct RewardTerms {
  double forward = 0.0;  // forward_reward_weight * x_velocity
  double control = 0.0;  // ctrl_cost_weight * |action|^2 (raw action, unclipped); a cost, >= 0
  double contact = 0.0;  // contact cost (Ant with use_contact_forces only); a cost, >= 0
  double healthy = 0.0;  // healthy/survive reward as paid this step
};

struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // the task's own end condition (e.g. unhealthy); never set by the time limit
  bool truncated = false;   // the time limit was reached on this step
  RewardTerms terms;
  double x_position = 0.0;  // the forward position after the step (task-specific source, see docs/envs.md)
  double x_velocity = 0.0;  // (x after - x before) / dt
  double y_position = 0.0;  // for planar-free tasks (Ant, Humanoid, Swimmer); 0 otherwise
  double y_velocity = 0.0;

  bool done() const { return terminated || truncated; }
};

class Env {
 public:
  virtual ~Env() = default;

  virtual const TaskSpec& spec() const = 0;

  // Starts an episode: initial state + noise drawn from `rng`; writes spec().obs_dim values to obs.
  virtual void Reset(Rng& rng, double* obs) = 0;
  // Same, with the stream Rng::Stream(seed, "env-reset"). (Implementations: add `using Env::Reset;` so that
  // overriding the Rng form does not hide this one.)
  void Reset(uint64_t seed, double* obs) {
    Rng rng = Rng::Stream(seed, "env-reset");
    Reset(rng, obs);
  }

  // Advances one env step with spec().action_dim values (used as given: not clipped) and writes the next
  // observation. Precondition: Reset() was called and the last step was not done(). Does not allocate.
  virtual StepResult Step(const double* action, double* obs) = 0;

  // Env steps taken since the last Reset().
  virtual int elapsed_steps() const = 0;

  // The physics state (spec().nq / spec().nv values) for replay and alignment checks; empty if the task has none.
  virtual std::span<const double> qpos() const = 0;
  virtual std::span<const double> qvel() const = 0;
};

}  // namespace lcerl::env
