#include "common/episode/task_options.h"

#include "common/config/memg_config.h"

namespace lcerl::episode {

env::TaskOptions TaskOptionsFromConfig(const config::TaskConfig& task) {
  env::TaskOptions o;
  if (task.has_terminate_when_unhealthy()) o.terminate_when_unhealthy = task.terminate_when_unhealthy();
  if (task.has_exclude_current_positions_from_observation()) {
    o.exclude_current_positions_from_observation = task.exclude_current_positions_from_observation();
  }
  if (task.has_reset_noise_scale()) o.reset_noise_scale = task.reset_noise_scale();
  if (task.has_ctrl_cost_weight()) o.ctrl_cost_weight = task.ctrl_cost_weight();
  if (task.has_forward_reward_weight()) o.forward_reward_weight = task.forward_reward_weight();
  if (task.has_healthy_reward()) o.healthy_reward = task.healthy_reward();
  if (task.has_use_contact_forces()) o.use_contact_forces = task.use_contact_forces();
  if (task.has_contact_cost_weight()) o.contact_cost_weight = task.contact_cost_weight();
  o.max_episode_steps = task.max_episode_steps();
  if (task.name() == env::memg::kMemgTaskName) o.memg = config::MemgParamsFromConfig(task.memg());
  return o;
}

}  // namespace lcerl::episode
