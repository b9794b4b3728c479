#include "common/env/registry.h"

#include <array>
#include <cmath>

#include "common/env/memg/memg_env.h"
#include "common/env/model_store.h"
#include "common/env/mujoco_env.h"

namespace lcerl::env {

namespace {

// Listed in the order `lcerl-env list` prints them.
const std::array<const TaskDefinition*, 6> kTasks = {&kAntTask,      &kHalfCheetahTask, &kHopperTask,
                                                     &kHumanoidTask, &kSwimmerTask,     &kWalker2dTask};

const TaskDefinition* Find(std::string_view name) {
  for (const TaskDefinition* t : kTasks)
    if (t->defaults->name == name) return t;
  return nullptr;
}

Status UnknownTask(std::string_view name) {
  std::string known;
  for (const TaskDefinition* t : kTasks) known += (known.empty() ? "" : ", ") + t->defaults->name;
  known += std::string(", ") + memg::kMemgTaskName;
  return Status::NotFound("unknown task '" + std::string(name) + "'; known tasks: " + known);
}

// Applies the v4 keyword options over the task's defaults, rejecting keywords the v4 task does not have.
StatusOr<TaskParams> Resolve(const TaskDefinition& task, const TaskOptions& o) {
  TaskParams p = *task.defaults;
  Status bad = Status::OK();
  auto take = [&](const auto& opt, uint32_t bit, const char* keyword, auto& field) {
    if (!opt.has_value() || !bad.ok()) return;
    if ((p.accepted_options & bit) == 0) {
      bad = Status::InvalidArgument(p.name + " has no option " + keyword);
      return;
    }
    field = *opt;
  };
  auto take_range = [&](const auto& opt, uint32_t bit, const char* keyword, Range& field) {
    if (!opt.has_value() || !bad.ok()) return;
    if ((p.accepted_options & bit) == 0) {
      bad = Status::InvalidArgument(p.name + " has no option " + keyword);
      return;
    }
    if (std::isnan(opt->first) || std::isnan(opt->second) || opt->first > opt->second) {
      bad = Status::InvalidArgument(std::string(keyword) + " must be (low, high) with low <= high");
      return;
    }
    field = {opt->first, opt->second};
  };
  take(o.terminate_when_unhealthy, kOptTerminate, "terminate_when_unhealthy", p.terminate_when_unhealthy);
  take(o.exclude_current_positions_from_observation, kOptExclude, "exclude_current_positions_from_observation",
       p.exclude_current_positions);
  take(o.reset_noise_scale, kOptNoise, "reset_noise_scale", p.reset_noise_scale);
  take(o.ctrl_cost_weight, kOptCtrlWeight, "ctrl_cost_weight", p.ctrl_cost_weight);
  take(o.forward_reward_weight, kOptForwardWeight, "forward_reward_weight", p.forward_reward_weight);
  take(o.healthy_reward, kOptHealthyReward, "healthy_reward", p.healthy_reward);
  take(o.use_contact_forces, kOptContactForces, "use_contact_forces", p.use_contact_forces);
  take(o.contact_cost_weight, kOptContactWeight, "contact_cost_weight", p.contact_cost_weight);
  take_range(o.contact_force_range, kOptContactRange, "contact_force_range", p.contact_force_range);
  take_range(o.healthy_z_range, kOptHealthyZ, "healthy_z_range", p.healthy_z_range);
  take_range(o.healthy_state_range, kOptHealthyState, "healthy_state_range", p.healthy_state_range);
  take_range(o.healthy_angle_range, kOptHealthyAngle, "healthy_angle_range", p.healthy_angle_range);
  if (!bad.ok()) return bad;
  if (o.max_episode_steps.has_value()) {
    if (*o.max_episode_steps <= 0) return Status::InvalidArgument("max_episode_steps must be positive");
    p.max_episode_steps = *o.max_episode_steps;
  }
  if (!(p.reset_noise_scale >= 0.0)) return Status::InvalidArgument("reset_noise_scale must be >= 0");
  return p;
}

struct Prepared {
  const TaskDefinition* task;
  TaskParams params;
  SharedModel model;
};

// MEMG-v0 is not a MuJoCo task: it takes only options.memg (max_episode_steps is ignored: an episode is a day).
StatusOr<std::unique_ptr<memg::MemgEnv>> MakeMemg(const TaskOptions& o) {
  if (o.terminate_when_unhealthy || o.exclude_current_positions_from_observation || o.reset_noise_scale ||
      o.ctrl_cost_weight || o.forward_reward_weight || o.healthy_reward || o.use_contact_forces ||
      o.contact_cost_weight || o.contact_force_range || o.healthy_z_range || o.healthy_state_range ||
      o.healthy_angle_range || !o.model_file.empty())
    return Status::InvalidArgument(std::string(memg::kMemgTaskName) + " takes only the microgrid options (task.memg)");
  return memg::MemgEnv::Make(o.memg.value_or(memg::kDefaultMemgParams));
}

StatusOr<Prepared> Prepare(std::string_view name, const TaskOptions& options) {
  const TaskDefinition* task = Find(name);
  if (task != nullptr && options.memg.has_value())
    return Status::InvalidArgument(std::string(name) + " has no microgrid options (task.memg is for MEMG-v0)");
  if (task == nullptr) return UnknownTask(name);
  StatusOr<TaskParams> params = Resolve(*task, options);
  if (!params.ok()) return params.status();
  std::string path = options.model_file;
  if (path.empty()) {
    StatusOr<std::string> found = FindShippedModel(params->model_file);
    if (!found.ok()) return found.status();
    path = *found;
  }
  StatusOr<SharedModel> model = LoadModel(path);
  if (!model.ok()) return model.status();
  return Prepared{task, std::move(*params), std::move(*model)};
}

}  // namespace

std::vector<std::string> RegisteredTaskNames() {
  std::vector<std::string> names;
  for (const TaskDefinition* t : kTasks) names.push_back(t->defaults->name);
  names.push_back(memg::kMemgTaskName);
  return names;
}

bool IsRegisteredTask(std::string_view name) { return Find(name) != nullptr || name == memg::kMemgTaskName; }

StatusOr<TaskSpec> DescribeTask(std::string_view name, const TaskOptions& options) {
  if (name == memg::kMemgTaskName) {
    StatusOr<std::unique_ptr<memg::MemgEnv>> env = MakeMemg(options);
    if (!env.ok()) return env.status();
    return (*env)->spec();
  }
  StatusOr<Prepared> prepared = Prepare(name, options);
  if (!prepared.ok()) return prepared.status();
  const mjModel& m = *prepared->model;
  const TaskParams& p = prepared->params;
  TaskSpec spec;
  spec.name = p.name;
  spec.obs_dim = prepared->task->obs_dim(m, p);
  spec.action_dim = m.nu;
  for (int i = 0; i < m.nu; ++i) {
    bool limited = m.actuator_ctrllimited[i] != 0;
    spec.action_low.push_back(limited ? m.actuator_ctrlrange[2 * i] : -INFINITY);
    spec.action_high.push_back(limited ? m.actuator_ctrlrange[2 * i + 1] : INFINITY);
  }
  spec.max_episode_steps = p.max_episode_steps;
  spec.frame_skip = p.frame_skip;
  spec.dt = m.opt.timestep * p.frame_skip;
  spec.nq = m.nq;
  spec.nv = m.nv;
  return spec;
}

StatusOr<std::unique_ptr<Env>> MakeEnv(std::string_view name, const TaskOptions& options) {
  if (name == memg::kMemgTaskName) {
    StatusOr<std::unique_ptr<memg::MemgEnv>> env = MakeMemg(options);
    if (!env.ok()) return env.status();
    return std::unique_ptr<Env>(std::move(*env));
  }
  StatusOr<Prepared> prepared = Prepare(name, options);
  if (!prepared.ok()) return prepared.status();
  std::unique_ptr<MujocoEnv> env = prepared->task->make(prepared->model, prepared->params);
  if (env == nullptr) return Status::InvalidArgument("model does not have the bodies " + std::string(name) + " needs");
  return std::unique_ptr<Env>(std::move(env));
}

}  // namespace lcerl::env
