#include "learner/embedded_trainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/config/lcerl_config.pb.h"
#include "common/env/registry.h"
#include "common/nn/actor_file.h"
#include "common/nn/malloc_tuning.h"
#include "learner/trainer_config.h"

namespace lcerl::learner {
namespace {

// Contextual bandit: s ~ U(-1, 1)^3, one step, r = -|a - tanh(M s)|^2. The optimal return is 0; a uniform random
// policy gets about -1.
class BanditEnv : public env::Env {
 public:
  BanditEnv() {
    spec_.name = "Bandit-test";
    spec_.obs_dim = 3;
    spec_.action_dim = 2;
    spec_.action_low = {-1.0, -1.0};
    spec_.action_high = {1.0, 1.0};
    spec_.max_episode_steps = 1;
  }
  const env::TaskSpec& spec() const override { return spec_; }
  void Reset(Rng& rng, double* obs) override {
    for (int i = 0; i < 3; ++i) obs[i] = state_[i] = rng.Uniform(-1.0, 1.0);
    steps_ = 0;
  }
  env::StepResult Step(const double* action, double* obs) override {
    static constexpr double kM[2][3] = {{1.0, -0.5, 0.3}, {0.2, 0.8, -1.0}};
    env::StepResult result;
    for (int j = 0; j < 2; ++j) {
      const double best = std::tanh(kM[j][0] * state_[0] + kM[j][1] * state_[1] + kM[j][2] * state_[2]);
      result.reward -= (action[j] - best) * (action[j] - best);
    }
    for (int i = 0; i < 3; ++i) obs[i] = state_[i];
    result.terminated = true;
    ++steps_;
    return result;
  }
  int elapsed_steps() const override { return steps_; }
  std::span<const double> qpos() const override { return {}; }
  std::span<const double> qvel() const override { return {}; }

 private:
  env::TaskSpec spec_;
  double state_[3] = {0, 0, 0};
  int steps_ = 0;
};

// 1-D point mass: obs (x, v), force a in [-1, 1], v' = v + 0.1 a, x' = x + 0.1 v', r = -x'^2; 40 steps, then
// truncated (never terminated), so values must bootstrap through time and through the truncation.
class PointMassEnv : public env::Env {
 public:
  PointMassEnv() {
    spec_.name = "PointMass-test";
    spec_.obs_dim = 2;
    spec_.action_dim = 1;
    spec_.action_low = {-1.0};
    spec_.action_high = {1.0};
    spec_.max_episode_steps = 40;
  }
  const env::TaskSpec& spec() const override { return spec_; }
  void Reset(Rng& rng, double* obs) override {
    x_ = rng.Uniform(-1.0, 1.0);
    v_ = 0.0;
    steps_ = 0;
    obs[0] = x_;
    obs[1] = v_;
  }
  env::StepResult Step(const double* action, double* obs) override {
    v_ += 0.1 * action[0];
    x_ += 0.1 * v_;
    ++steps_;
    env::StepResult result;
    result.reward = -x_ * x_;
    result.truncated = steps_ >= spec_.max_episode_steps;
    obs[0] = x_;
    obs[1] = v_;
    return result;
  }
  int elapsed_steps() const override { return steps_; }
  std::span<const double> qpos() const override { return {}; }
  std::span<const double> qvel() const override { return {}; }

 private:
  env::TaskSpec spec_;
  double x_ = 0, v_ = 0;
  int steps_ = 0;
};

TrainerOptions BanditOptions(Algorithm algorithm) {
  TrainerOptions o;
  o.env_factory = []() -> StatusOr<std::unique_ptr<env::Env>> { return std::unique_ptr<env::Env>(new BanditEnv); };
  o.algorithm = algorithm;
  o.seed = 3;
  o.total_steps = 4000;
  o.start_steps = 500;
  o.eval_interval = 1500;
  o.eval_episodes = 50;
  o.progress_seconds = 0;
  o.td3.hidden = {64, 64};
  o.td3.batch_size = 64;
  o.td3.actor_lr = 1e-3;
  o.td3.critic_lr = 1e-3;
  return o;
}

std::string OutDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcerl_trainer_test_" + name)).string();
}

TEST(EmbeddedTrainerTest, Td3LearnsTheContextualBandit) {
  nn::TuneMallocForTraining();
  const std::string dir = OutDir("td3");
  TrainerResult result;
  ASSERT_TRUE(TrainEmbedded(BanditOptions(Algorithm::kTd3), dir, &result).ok());
  EXPECT_GT(result.final_eval.return_mean, -0.05);

  // The curve: header, a row at 0 and at every multiple of the interval, and a final row at the budget.
  std::ifstream curve(dir + "/curve.csv");
  std::string line;
  std::getline(curve, line);
  EXPECT_EQ(line,
            "counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,best_archive_return_mean,"
            "best_archive_return_std");
  std::vector<int64_t> steps;
  double last_mean = 0;
  while (std::getline(curve, line)) {
    std::stringstream row(line);
    std::string field;
    std::getline(row, field, ',');
    steps.push_back(std::stoll(field));
    std::getline(row, field, ',');
    std::getline(row, field, ',');
    std::getline(row, field, ',');
    last_mean = std::stod(field);
    EXPECT_EQ(line.substr(line.size() - 2), ",,");  // no archive for TD3
  }
  EXPECT_EQ(steps, (std::vector<int64_t>{0, 1500, 3000, 4000}));
  EXPECT_EQ(last_mean, result.final_eval.return_mean);  // %.17g reads back exactly

  StatusOr<nn::ActorSnapshot> actor = nn::LoadActor(dir + "/final_actor.pb");
  ASSERT_TRUE(actor.ok());
  EXPECT_EQ(actor->params, result.final_actor);
  std::filesystem::remove_all(dir);
}

TEST(EmbeddedTrainerTest, DdpgLearnsTheContextualBandit) {
  nn::TuneMallocForTraining();
  const std::string dir = OutDir("ddpg");
  TrainerResult result;
  ASSERT_TRUE(TrainEmbedded(BanditOptions(Algorithm::kDdpg), dir, &result).ok());
  EXPECT_GT(result.final_eval.return_mean, -0.05);
  std::filesystem::remove_all(dir);
}

// The bandit's options on the point mass, 8,000 steps.
TrainerOptions PointMassOptions(Algorithm algorithm) {
  TrainerOptions o = BanditOptions(algorithm);
  o.env_factory = []() -> StatusOr<std::unique_ptr<env::Env>> { return std::unique_ptr<env::Env>(new PointMassEnv); };
  o.total_steps = 8000;
  o.start_steps = 1000;
  o.eval_interval = 4000;
  return o;
}

// The learner must get most of the way from doing nothing to a hand-tuned PD controller, or beyond, on the same
// evaluation episodes.
void ExpectControlsThePointMass(const TrainerOptions& o, const std::string& name) {
  nn::TuneMallocForTraining();
  PointMassEnv eval_env;
  const uint64_t eval_seed = o.seed + o.eval_seed_offset;
  const double idle = EvaluatePolicy(eval_env, [](const float*, float* a) { a[0] = 0; }, eval_seed, 50).return_mean;
  const double pd = EvaluatePolicy(eval_env, [](const float* s, float* a) {
                      a[0] = std::clamp(-8.0f * s[0] - 4.0f * s[1], -1.0f, 1.0f);
                    }, eval_seed, 50).return_mean;
  TrainerResult result;
  ASSERT_TRUE(TrainEmbedded(o, OutDir(name), &result).ok());
  std::filesystem::remove_all(OutDir(name));
  EXPECT_GT(result.final_eval.return_mean, pd - 0.1 * (pd - idle)) << "idle " << idle << ", PD " << pd;
}

TEST(EmbeddedTrainerTest, Td3ControlsThePointMass) {
  ExpectControlsThePointMass(PointMassOptions(Algorithm::kTd3), "pointmass");
}

// 1,200 bandit steps with one and with two learner threads (set_threads sets them in the options).
void ExpectSameActorWithOneAndTwoThreads(TrainerOptions one, void (*set_threads)(TrainerOptions*, int),
                                         const std::string& name) {
  nn::TuneMallocForTraining();
  one.total_steps = 1200;
  TrainerOptions two = one;
  set_threads(&one, 1);
  set_threads(&two, 2);
  TrainerResult a, b;
  ASSERT_TRUE(TrainEmbedded(one, OutDir(name + "1"), &a).ok());
  ASSERT_TRUE(TrainEmbedded(two, OutDir(name + "2"), &b).ok());
  EXPECT_EQ(a.final_actor, b.final_actor);
  EXPECT_EQ(a.final_eval.return_mean, b.final_eval.return_mean);
  std::filesystem::remove_all(OutDir(name + "1"));
  std::filesystem::remove_all(OutDir(name + "2"));
}

TEST(EmbeddedTrainerTest, SameSeedSameActorWithOneAndTwoThreads) {
  ExpectSameActorWithOneAndTwoThreads(
      BanditOptions(Algorithm::kTd3), [](TrainerOptions* o, int threads) { o->td3.threads = threads; }, "det");
}

// SAC with the bandit's small networks (its own options: TrainerOptions::sac).
TrainerOptions SacOptionsFor(TrainerOptions o) {
  o.algorithm = Algorithm::kSac;
  o.sac.hidden = o.td3.hidden;
  o.sac.batch_size = o.td3.batch_size;
  o.sac.actor_lr = o.td3.actor_lr;
  o.sac.critic_lr = o.td3.critic_lr;
  o.sac.alpha_lr = 1e-3;
  return o;
}

TEST(EmbeddedTrainerTest, SacLearnsTheContextualBandit) {
  nn::TuneMallocForTraining();
  const std::string dir = OutDir("sac");
  TrainerResult result;
  ASSERT_TRUE(TrainEmbedded(SacOptionsFor(BanditOptions(Algorithm::kTd3)), dir, &result).ok());
  EXPECT_GT(result.final_eval.return_mean, -0.05);
  // final_actor.pb holds the deterministic policy, as a TD3-shaped actor that `lcerl eval` runs.
  StatusOr<nn::ActorSnapshot> actor = nn::LoadActor(dir + "/final_actor.pb");
  ASSERT_TRUE(actor.ok());
  EXPECT_EQ(actor->shape.sizes, (std::vector<int>{3, 64, 64, 2}));
  EXPECT_EQ(actor->params, result.final_actor);
  std::filesystem::remove_all(dir);
}

TEST(EmbeddedTrainerTest, SacControlsThePointMass) {
  ExpectControlsThePointMass(SacOptionsFor(PointMassOptions(Algorithm::kTd3)), "sac_pointmass");
}

TEST(EmbeddedTrainerTest, SacSameSeedSameActorWithOneAndTwoThreads) {
  ExpectSameActorWithOneAndTwoThreads(
      SacOptionsFor(BanditOptions(Algorithm::kTd3)), [](TrainerOptions* o, int threads) { o->sac.threads = threads; },
      "sac_det");
}

// SAC on a real MuJoCo task, from a run config as `lcerl train` reads it: a short Hopper-v4 run with small networks
// must end far above a uniform random policy on the same evaluation episodes (about 18 here).
TEST(EmbeddedTrainerTest, SacOnHopperEndsFarAboveARandomPolicy) {
  nn::TuneMallocForTraining();
  setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, 0);
  config::RunConfig run;
  run.set_algorithm(config::SAC);
  run.set_seed(1);
  run.mutable_task()->set_name("Hopper-v4");
  run.mutable_td3()->set_hidden_width(64);
  run.mutable_td3()->set_start_steps(1000);
  run.mutable_td3()->set_threads(1);
  run.mutable_budget()->set_counted_steps(10000);
  run.mutable_eval()->set_interval_steps(5000);
  run.mutable_eval()->set_episodes(5);
  TrainerOptions o = TrainerOptionsFromConfig(run);
  o.progress_seconds = 0;
  auto eval_env = env::MakeEnv("Hopper-v4", o.task_options);
  ASSERT_TRUE(eval_env.ok()) << eval_env.status().ToString();
  Rng rng(5);
  const double random = EvaluatePolicy(**eval_env, [&rng](const float*, float* a) {
                          for (int k = 0; k < 3; ++k) a[k] = static_cast<float>(rng.Uniform(-1, 1));
                        }, o.seed + o.eval_seed_offset, 5).return_mean;
  TrainerResult result;
  ASSERT_TRUE(TrainEmbedded(o, OutDir("sac_hopper"), &result).ok());
  std::filesystem::remove_all(OutDir("sac_hopper"));
  EXPECT_GT(result.final_eval.return_mean, 5 * random) << "random " << random;
}

TEST(EmbeddedTrainerTest, RejectsBadOptions) {
  TrainerOptions o = BanditOptions(Algorithm::kTd3);
  o.eval_interval = 0;
  EXPECT_EQ(TrainEmbedded(o, OutDir("bad")).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace lcerl::learner
