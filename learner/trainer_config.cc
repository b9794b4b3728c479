#include "learner/trainer_config.h"

#include "common/config/config.h"
#include "common/episode/task_options.h"

namespace lcerl::learner {

TrainerOptions TrainerOptionsFromConfig(const lcerl::config::RunConfig& config) {
  TrainerOptions o;
  const config::TaskConfig& task = config.task();
  o.task = task.name();
  o.task_options = episode::TaskOptionsFromConfig(task);

  // ERL's RL learner is erl.learner (TD3 or DDPG); LCERL's is TD3.
  const config::Algorithm learner = config.algorithm() == config::ERL ? config.erl().learner() : config.algorithm();
  o.algorithm = learner == config::DDPG  ? Algorithm::kDdpg
                : learner == config::SAC ? Algorithm::kSac
                                         : Algorithm::kTd3;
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
  // SAC: the off-policy learner's shared fields, then its own (lcerl_config.proto, SacConfig).
  const config::SacConfig& sac = config.sac();
  o.sac.hidden = o.td3.hidden;
  o.sac.actor_lr = o.td3.actor_lr;
  o.sac.critic_lr = o.td3.critic_lr;
  o.sac.gamma = o.td3.gamma;
  o.sac.tau = o.td3.tau;
  o.sac.batch_size = o.td3.batch_size;
  o.sac.threads = o.td3.threads;
  o.sac.alpha_lr = sac.alpha_lr();
  o.sac.auto_alpha = sac.auto_alpha();
  o.sac.initial_alpha = sac.initial_alpha();
  if (sac.has_target_entropy()) o.sac.target_entropy = sac.target_entropy();
  o.sac.log_std_min = static_cast<float>(sac.log_std_min());
  o.sac.log_std_max = static_cast<float>(sac.log_std_max());
  o.checkpoint_interval = config.checkpoint().interval_steps();
  o.config_text = config::DefiningConfigText(config);
  return o;
}

}  // namespace lcerl::learner
