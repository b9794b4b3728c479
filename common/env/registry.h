// The task registry: every environment by its Gymnasium name ("Hopper-v4", ...), with the v4 keyword options, and
// the multi-energy microgrid MEMG-v0 (docs/memg.md) with its own option set.
// Each task's defaults are one table (docs/envs.md); an option the v4 task does not have is an InvalidArgument.
// Models are loaded once per process per file (serially, under a lock) and shared read-only by all instances.
// Thread safety: every function here may be called concurrently.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/env/env.h"
#include "common/env/memg/memg_spec.h"
#include "common/util/status.h"

namespace lcerl::env {

// The v4 constructor keywords. Unset = the task's default. Ranges are (low, high).
struct TaskOptions {
  std::optional<bool> terminate_when_unhealthy;                    // Ant, Hopper, Humanoid, Walker2d
  std::optional<bool> exclude_current_positions_from_observation;  // all
  std::optional<double> reset_noise_scale;                         // all
  std::optional<double> ctrl_cost_weight;                          // all
  std::optional<double> forward_reward_weight;                     // all but Ant
  std::optional<double> healthy_reward;                            // Ant, Hopper, Humanoid, Walker2d
  std::optional<bool> use_contact_forces;                          // Ant
  std::optional<double> contact_cost_weight;                       // Ant
  std::optional<std::pair<double, double>> contact_force_range;    // Ant
  std::optional<std::pair<double, double>> healthy_z_range;        // Ant, Hopper, Humanoid, Walker2d
  std::optional<std::pair<double, double>> healthy_state_range;    // Hopper
  std::optional<std::pair<double, double>> healthy_angle_range;    // Hopper, Walker2d
  std::optional<int> max_episode_steps;                            // all (gym.make's max_episode_steps)
                                                                   // but MEMG-v0 (always one day; ignored)
  // An MJCF file to use instead of the shipped model (e.g. to compare against a reference). Empty = shipped.
  std::string model_file;
  // MEMG-v0 only, which takes none of the options above: its whole parameter set. Unset = the spec's defaults.
  std::optional<memg::MemgParams> memg;
};

std::vector<std::string> RegisteredTaskNames();
bool IsRegisteredTask(std::string_view name);

// The spec a MakeEnv(name, options) env would have (loads the model if it is not loaded yet).
// NotFound for an unknown name (the message lists the known ones); InvalidArgument for a bad option;
// NotFound/IOError if the model file is missing (the message names every path tried).
StatusOr<TaskSpec> DescribeTask(std::string_view name, const TaskOptions& options = {});

// A new instance; call Reset() before Step(). Errors as DescribeTask.
StatusOr<std::unique_ptr<Env>> MakeEnv(std::string_view name, const TaskOptions& options = {});

// Where shipped models are looked for, in order: $LCERL_MODEL_DIR if set (then only there), else
// <directory of the running executable>/../share/lcerl/models.
std::vector<std::string> ModelSearchDirs();

}  // namespace lcerl::env
