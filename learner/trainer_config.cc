#include "learner/trainer_config.h"

namespace lcerl::learner {

TrainerOptions TrainerOptionsFromConfig(const lcerl::config::RunConfig& config) {
  TrainerOptions o;
  const config::TaskConfig& task = config.task();
  o.task = task.name();
  if (task.has_terminate_when_unhealthy()) o.task_options.terminate_when_unhealthy = task.terminate_when_unhealthy();
  if (task.has_exclude_current_positions_from_observation()) {
    o.task_options.exclude_current_positions_from_observation = task.exclude_current_positions_from_observation();
  }
  if (task.has_reset_noise_scale()) o.task_options.reset_noise_scale = task.reset_noise_scale();
  if (task.has_ctrl_cost_weight()) o.task_options.ctrl_cost_weight = task.ctrl_cost_weight();
  if (task.has_forward_reward_weight()) o.task_options.forward_reward_weight = task.forward_reward_weight();
  if (task.has_healthy_reward()) o.task_options.healthy_reward = task.healthy_reward();
  if (task.has_use_contact_forces()) o.task_options.use_contact_forces = task.use_contact_forces();
  if (task.has_contact_cost_weight()) o.task_options.contact_cost_weight = task.contact_cost_weight();
  o.task_options.max_episode_steps = task.max_episode_steps();

  o.algorithm = config.algorithm() == config::DDPG ? Algorithm::kDdpg : Algorithm::kTd3;
  o.seed = config.seed();
  o.total_steps = config.budget().counted_steps();
  o.eval_interval = config.eval().interval_steps();
  o.eval_episodes = config.eval().episodes();
  o.eval_seed_offset = static_cast<uint64_t>(config.eval().seed_offset());

  const config::Td3Config& td3 = config.td3();
  o.start_steps = td3.start_steps();
  o.exploration_noise = td3.exploration_noise();
  o.replay_capacity = td3.replay_capacity();
  o.td3.hidden.assign(td3.hidden_layers(), td3.hidden_width());
  o.td3.actor_lr = td3.actor_lr();
  o.td3.critic_lr = td3.critic_lr();
  o.td3.gamma = static_cast<float>(td3.gamma());
  o.td3.tau = static_cast<float>(td3.tau());
  o.td3.batch_size = td3.batch_size();
  o.td3.policy_noise = static_cast<float>(td3.policy_noise());
  o.td3.noise_clip = static_cast<float>(td3.noise_clip());
  o.td3.policy_delay = td3.policy_delay();
  o.td3.threads = td3.threads();
  return o;
}

}  // namespace lcerl::learner
