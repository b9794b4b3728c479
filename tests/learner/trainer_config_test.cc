#include "learner/trainer_config.h"

#include <gtest/gtest.h>

namespace lcerl::learner {
namespace {

TEST(TrainerConfigTest, DefaultsAreTheSpecsTd3) {
  config::RunConfig run;
  run.set_algorithm(config::TD3);
  const TrainerOptions o = TrainerOptionsFromConfig(run);
  EXPECT_EQ(o.task, "Hopper-v4");
  EXPECT_EQ(o.algorithm, Algorithm::kTd3);
  EXPECT_EQ(o.total_steps, 1000000);
  EXPECT_EQ(o.start_steps, 25000);
  EXPECT_EQ(o.eval_interval, 5000);
  EXPECT_EQ(o.eval_episodes, 10);
  EXPECT_EQ(o.eval_seed_offset, 100u);
  EXPECT_EQ(o.td3.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(o.td3.batch_size, 256);
  EXPECT_FLOAT_EQ(o.td3.tau, 0.005f);
  EXPECT_EQ(o.td3.policy_delay, 2);
}

TEST(TrainerConfigTest, CarriesOverrides) {
  config::RunConfig run;
  run.set_algorithm(config::DDPG);
  run.set_seed(7);
  run.mutable_task()->set_name("Walker2d-v4");
  run.mutable_task()->set_terminate_when_unhealthy(false);
  run.mutable_td3()->set_hidden_width(64);
  run.mutable_td3()->set_hidden_layers(3);
  run.mutable_td3()->set_threads(1);
  run.mutable_budget()->set_counted_steps(1234);
  const TrainerOptions o = TrainerOptionsFromConfig(run);
  EXPECT_EQ(o.algorithm, Algorithm::kDdpg);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.task, "Walker2d-v4");
  EXPECT_EQ(o.task_options.terminate_when_unhealthy, std::optional<bool>(false));
  EXPECT_EQ(o.td3.hidden, (std::vector<int>{64, 64, 64}));
  EXPECT_EQ(o.td3.threads, 1);
  EXPECT_EQ(o.total_steps, 1234);
}

// SAC reads the off-policy learner's shared fields from td3.* and its own from sac.*; an unset target entropy
// stays NaN (SacOptions: -|A|, once the task's action dimension is known).
TEST(TrainerConfigTest, SacTakesTheSharedFieldsFromTd3AndItsOwnFromSac) {
  config::RunConfig run;
  run.set_algorithm(config::SAC);
  run.mutable_td3()->set_hidden_width(64);
  run.mutable_td3()->set_batch_size(100);
  run.mutable_td3()->set_actor_lr(1e-3);
  run.mutable_td3()->set_threads(1);
  run.mutable_sac()->set_alpha_lr(5e-4);
  run.mutable_sac()->set_log_std_min(-5);
  TrainerOptions o = TrainerOptionsFromConfig(run);
  EXPECT_EQ(o.algorithm, Algorithm::kSac);
  EXPECT_EQ(o.sac.hidden, (std::vector<int>{64, 64}));
  EXPECT_EQ(o.sac.batch_size, 100);
  EXPECT_DOUBLE_EQ(o.sac.actor_lr, 1e-3);
  EXPECT_DOUBLE_EQ(o.sac.critic_lr, 3e-4);
  EXPECT_FLOAT_EQ(o.sac.gamma, 0.99f);
  EXPECT_FLOAT_EQ(o.sac.tau, 0.005f);
  EXPECT_EQ(o.sac.threads, 1);
  EXPECT_DOUBLE_EQ(o.sac.alpha_lr, 5e-4);
  EXPECT_TRUE(o.sac.auto_alpha);
  EXPECT_DOUBLE_EQ(o.sac.initial_alpha, 1.0);
  EXPECT_FLOAT_EQ(o.sac.log_std_min, -5.0f);
  EXPECT_FLOAT_EQ(o.sac.log_std_max, 2.0f);
  o.sac.act_dim = 3;
  EXPECT_DOUBLE_EQ(o.sac.TargetEntropy(), -3.0);
  run.mutable_sac()->set_target_entropy(-1.5);
  EXPECT_DOUBLE_EQ(TrainerOptionsFromConfig(run).sac.TargetEntropy(), -1.5);
}

}  // namespace
}  // namespace lcerl::learner
