// Tests of the Gymnasium-v4 tasks: spec table, compiled models vs reference figures, reward terms, health bounds,
// time limit, determinism, Humanoid contact forces, model lookup errors, batched stepping without allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "common/env/mujoco_env.h"
#include "common/env/registry.h"
#include "common/env/vector_env.h"
#include "tests/support/allocation_counter.h"

namespace lcerl::env {
namespace {

// The build tree's models, unless the caller points elsewhere.
const bool kModelDirSet = [] { return setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, 0) == 0; }();

std::unique_ptr<MujocoEnv> Make(const std::string& name, const TaskOptions& options = {}) {
  StatusOr<std::unique_ptr<Env>> env = MakeEnv(name, options);
  EXPECT_TRUE(env.ok()) << env.status().ToString();
  if (!env.ok()) return nullptr;
  return std::unique_ptr<MujocoEnv>(static_cast<MujocoEnv*>(env->release()));
}

struct SpecRow {
  const char* name;
  int obs_dim, obs_dim_with_positions, action_dim;
  double bound;
  int frame_skip;
  double dt;
};

// gym-v4-envs.md, per-env table.
const SpecRow kSpecTable[] = {
    {"Ant-v4", 27, 29, 8, 1.0, 5, 0.05},          {"HalfCheetah-v4", 17, 18, 6, 1.0, 5, 0.05},
    {"Hopper-v4", 11, 12, 3, 1.0, 4, 0.008},      {"Humanoid-v4", 376, 378, 17, 0.4, 5, 0.015},
    {"Swimmer-v4", 8, 10, 2, 1.0, 4, 0.04},       {"Walker2d-v4", 17, 18, 6, 1.0, 4, 0.008},
};

TEST(EnvRegistry, NamesAreTheSixV4TasksThenTheMicrogrid) {
  EXPECT_EQ(RegisteredTaskNames(), (std::vector<std::string>{"Ant-v4", "HalfCheetah-v4", "Hopper-v4", "Humanoid-v4",
                                                             "Swimmer-v4", "Walker2d-v4", "MEMG-v0"}));
  EXPECT_TRUE(IsRegisteredTask("Hopper-v4"));
  EXPECT_FALSE(IsRegisteredTask("Hopper-v3"));
}

TEST(EnvRegistry, SpecsMatchTheTable) {
  for (const SpecRow& row : kSpecTable) {
    SCOPED_TRACE(row.name);
    StatusOr<TaskSpec> spec = DescribeTask(row.name);
    ASSERT_TRUE(spec.ok()) << spec.status().ToString();
    EXPECT_EQ(spec->name, row.name);
    EXPECT_EQ(spec->obs_dim, row.obs_dim);
    EXPECT_EQ(spec->action_dim, row.action_dim);
    EXPECT_EQ(spec->frame_skip, row.frame_skip);
    EXPECT_NEAR(spec->dt, row.dt, 1e-15);
    EXPECT_EQ(spec->max_episode_steps, 1000);
    ASSERT_EQ(spec->action_low.size(), static_cast<size_t>(row.action_dim));
    for (int i = 0; i < row.action_dim; ++i) {
      EXPECT_EQ(spec->action_low[i], -row.bound);
      EXPECT_EQ(spec->action_high[i], row.bound);
    }
    TaskOptions with_positions;
    with_positions.exclude_current_positions_from_observation = false;
    StatusOr<TaskSpec> wide = DescribeTask(row.name, with_positions);
    ASSERT_TRUE(wide.ok());
    EXPECT_EQ(wide->obs_dim, row.obs_dim_with_positions);
    // The built env agrees with the description.
    auto env = Make(row.name);
    ASSERT_NE(env, nullptr);
    EXPECT_EQ(env->spec().obs_dim, row.obs_dim);
    EXPECT_EQ(env->spec().dt, spec->dt);
  }
}

TEST(EnvRegistry, AntContactForcesAdd84Dims) {
  TaskOptions o;
  o.use_contact_forces = true;
  StatusOr<TaskSpec> spec = DescribeTask("Ant-v4", o);
  ASSERT_TRUE(spec.ok());
  EXPECT_EQ(spec->obs_dim, 27 + 84);
}

TEST(EnvRegistry, UnknownTaskIsNotFoundNamingIt) {
  StatusOr<std::unique_ptr<Env>> env = MakeEnv("Hoppr-v4");
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), Status::Code::kNotFound);
  EXPECT_NE(env.status().message().find("Hoppr-v4"), std::string::npos);
  EXPECT_NE(env.status().message().find("Walker2d-v4"), std::string::npos);  // lists the known names
  EXPECT_EQ(DescribeTask("nope").status().code(), Status::Code::kNotFound);
}

TEST(EnvRegistry, OptionTheTaskLacksIsInvalid) {
  TaskOptions o;
  o.use_contact_forces = true;
  StatusOr<std::unique_ptr<Env>> env = MakeEnv("Hopper-v4", o);
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(env.status().message().find("use_contact_forces"), std::string::npos);
  TaskOptions bad_range;
  bad_range.healthy_z_range = std::make_pair(2.0, 1.0);
  EXPECT_EQ(MakeEnv("Walker2d-v4", bad_range).status().code(), Status::Code::kInvalidArgument);
}

TEST(EnvRegistry, MissingModelDirNamesThePathsTried) {
  const char* old = std::getenv("LCERL_MODEL_DIR");
  std::string saved = old ? old : "";
  setenv("LCERL_MODEL_DIR", "/nonexistent/lcerl-models", 1);
  StatusOr<std::unique_ptr<Env>> env = MakeEnv("Hopper-v4");
  setenv("LCERL_MODEL_DIR", saved.c_str(), 1);
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), Status::Code::kNotFound);
  EXPECT_NE(env.status().message().find("/nonexistent/lcerl-models/hopper.xml"), std::string::npos)
      << env.status().message();
  EXPECT_NE(env.status().message().find("LCERL_MODEL_DIR"), std::string::npos);
  EXPECT_TRUE(MakeEnv("Hopper-v4").ok());  // and works again once the directory is right
}

// Figures of the reference models (shared/reference/gym-mujoco-v4/*.xml compiled by MuJoCo 2.2.2 by hand).
struct ModelRow {
  const char* name;
  int nq, nv, nu, nbody;
  double timestep;
  int integrator;
  double total_mass;
};
const ModelRow kModelTable[] = {
    {"Ant-v4", 15, 14, 8, 14, 0.01, mjINT_RK4, 0.9108800827073915},
    {"HalfCheetah-v4", 9, 9, 6, 8, 0.01, mjINT_EULER, 14.000000000000002},
    {"Hopper-v4", 6, 6, 3, 5, 0.002, mjINT_RK4, 15.820013405927003},
    {"Humanoid-v4", 24, 23, 17, 14, 0.003, mjINT_RK4, 42.11603049212989},
    {"Swimmer-v4", 5, 5, 2, 4, 0.01, mjINT_RK4, 106.81415022205297},
    {"Walker2d-v4", 9, 9, 6, 8, 0.002, mjINT_RK4, 23.677136632555076},
};

TEST(EnvModels, CompiledModelsMatchReferenceFigures) {
  for (const ModelRow& row : kModelTable) {
    SCOPED_TRACE(row.name);
    auto env = Make(row.name);
    ASSERT_NE(env, nullptr);
    const mjModel* m = env->model();
    EXPECT_EQ(m->nq, row.nq);
    EXPECT_EQ(m->nv, row.nv);
    EXPECT_EQ(m->nu, row.nu);
    EXPECT_EQ(m->nbody, row.nbody);
    EXPECT_EQ(m->opt.timestep, row.timestep);
    EXPECT_EQ(m->opt.integrator, row.integrator);
    double mass = 0.0;
    for (int b = 0; b < m->nbody; ++b) mass += m->body_mass[b];
    EXPECT_NEAR(mass, row.total_mass, 1e-12);
  }
  auto humanoid = Make("Humanoid-v4");
  EXPECT_EQ(humanoid->model()->opt.solver, mjSOL_PGS);
  EXPECT_EQ(humanoid->model()->opt.iterations, 50);
}

TEST(EnvModels, ModelIsSharedBetweenInstances) {
  auto a = Make("Walker2d-v4");
  auto b = Make("Walker2d-v4");
  EXPECT_EQ(a->model(), b->model());
  EXPECT_NE(a->data(), b->data());
}

std::vector<double> Zeros(int n) { return std::vector<double>(n, 0.0); }

TEST(EnvRewards, HopperStandingStillEarnsExactlyTheHealthyReward) {
  auto env = Make("Hopper-v4");
  const mjModel* m = env->model();
  // A gravity-free copy of the physics would be another model; instead stand still where nothing moves x:
  // the initial pose, zero velocity, zero action. x can only move by contact/gravity coupling, checked below.
  std::vector<double> obs(env->spec().obs_dim), qvel = Zeros(m->nv), action = Zeros(3);
  env->SetState(m->qpos0, qvel.data(), obs.data());
  StepResult r = env->Step(action.data(), obs.data());
  EXPECT_EQ(r.terms.healthy, 1.0);
  EXPECT_EQ(r.terms.control, 0.0);
  EXPECT_EQ(r.terms.contact, 0.0);
  EXPECT_EQ(r.terms.forward, r.x_velocity);
  EXPECT_EQ(r.reward, r.terms.forward + 1.0);
  EXPECT_FALSE(r.terminated);
  if (r.x_velocity == 0.0) {
    EXPECT_EQ(r.reward, 1.0);
  }
  EXPECT_LT(std::fabs(r.x_velocity), 1e-3);
}

TEST(EnvRewards, RewardIsForwardPlusHealthyMinusCosts) {
  for (const SpecRow& row : kSpecTable) {
    SCOPED_TRACE(row.name);
    auto env = Make(row.name);
    std::vector<double> obs(env->spec().obs_dim), action(env->spec().action_dim);
    env->Reset(uint64_t{3}, obs.data());
    Rng rng(7);
    for (int t = 0; t < 20; ++t) {
      for (double& a : action) a = rng.Uniform(-1.0, 1.0);
      StepResult r = env->Step(action.data(), obs.data());
      EXPECT_EQ(r.reward, (r.terms.forward + r.terms.healthy) - (r.terms.control + r.terms.contact));
      EXPECT_NEAR(r.terms.forward, env->params().forward_reward_weight * r.x_velocity, 1e-15);
      if (r.done()) break;
    }
  }
}

TEST(EnvRewards, ControlCostUsesTheRawOutOfRangeAction) {
  auto env = Make("Hopper-v4");
  std::vector<double> obs(env->spec().obs_dim);
  env->Reset(uint64_t{0}, obs.data());
  const double action[3] = {2.0, -3.0, 0.5};
  StepResult r = env->Step(action, obs.data());
  EXPECT_EQ(r.terms.control, 1e-3 * (4.0 + 9.0 + 0.25));
  // MuJoCo clamps to ctrlrange internally but leaves ctrl as written.
  EXPECT_EQ(env->data()->ctrl[1], -3.0);

  // Humanoid: 17 entries, weight 0.1; the physics sees the clamped action (same trajectory as in-range one).
  auto a = Make("Humanoid-v4");
  auto b = Make("Humanoid-v4");
  std::vector<double> oa(376), ob(376), big(17), clamped(17);
  a->Reset(uint64_t{5}, oa.data());
  b->Reset(uint64_t{5}, ob.data());
  double squares = 0.0;
  for (int i = 0; i < 17; ++i) {
    big[i] = (i % 2 ? 1.0 : -1.0) * (0.5 + 0.1 * i);
    clamped[i] = std::clamp(big[i], -0.4, 0.4);
    squares += big[i] * big[i];
  }
  StepResult ra = a->Step(big.data(), oa.data());
  StepResult rb = b->Step(clamped.data(), ob.data());
  EXPECT_NEAR(ra.terms.control, 0.1 * squares, 1e-12);
  EXPECT_GT(ra.terms.control, rb.terms.control);
  for (int i = 0; i < a->model()->nq; ++i) EXPECT_EQ(a->qpos()[i], b->qpos()[i]);
}

// Health at a scripted state: qpos0 with one coordinate replaced.
bool HealthyWith(MujocoEnv& env, int qpos_index, double value, int qvel_index = -1, double qvel_value = 0.0) {
  const mjModel* m = env.model();
  std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq), qvel = Zeros(m->nv);
  if (qpos_index >= 0) qpos[qpos_index] = value;
  if (qvel_index >= 0) qvel[qvel_index] = qvel_value;
  env.SetState(qpos.data(), qvel.data(), nullptr);
  return env.IsHealthy();
}

constexpr double kEps = 1e-9;

TEST(EnvHealth, HopperBoundsAreStrict) {
  auto env = Make("Hopper-v4");
  EXPECT_TRUE(HealthyWith(*env, -1, 0));
  EXPECT_FALSE(HealthyWith(*env, 1, 0.7));  // z > 0.7
  EXPECT_TRUE(HealthyWith(*env, 1, 0.7 + kEps));
  EXPECT_TRUE(HealthyWith(*env, 1, 150.0));  // no upper z bound; z is not in the state-range check
  EXPECT_FALSE(HealthyWith(*env, 2, 0.2));  // -0.2 < angle < 0.2
  EXPECT_TRUE(HealthyWith(*env, 2, 0.2 - kEps));
  EXPECT_FALSE(HealthyWith(*env, 2, -0.2));
  EXPECT_TRUE(HealthyWith(*env, 2, -0.2 + kEps));
  EXPECT_FALSE(HealthyWith(*env, 3, 100.0));  // state_vector()[2:] strictly inside (-100, 100)
  EXPECT_TRUE(HealthyWith(*env, 3, 100.0 - kEps));
  EXPECT_FALSE(HealthyWith(*env, 4, -100.0));
  EXPECT_TRUE(HealthyWith(*env, 0, 1000.0));  // x is not part of the checked state
  EXPECT_FALSE(HealthyWith(*env, -1, 0, 0, 100.0));  // qvel[0] is
  EXPECT_TRUE(HealthyWith(*env, -1, 0, 0, 100.0 - 1e-6));
  EXPECT_FALSE(HealthyWith(*env, -1, 0, 5, -100.0));
}

TEST(EnvHealth, Walker2dBoundsAreStrict) {
  auto env = Make("Walker2d-v4");
  EXPECT_TRUE(HealthyWith(*env, -1, 0));
  EXPECT_FALSE(HealthyWith(*env, 1, 0.8));
  EXPECT_TRUE(HealthyWith(*env, 1, 0.8 + kEps));
  EXPECT_FALSE(HealthyWith(*env, 1, 2.0));
  EXPECT_TRUE(HealthyWith(*env, 1, 2.0 - kEps));
  EXPECT_FALSE(HealthyWith(*env, 2, 1.0));
  EXPECT_TRUE(HealthyWith(*env, 2, 1.0 - kEps));
  EXPECT_FALSE(HealthyWith(*env, 2, -1.0));
  EXPECT_TRUE(HealthyWith(*env, 2, -1.0 + kEps));
  EXPECT_TRUE(HealthyWith(*env, 3, 50.0));  // no state-range check in Walker2d-v4
}

TEST(EnvHealth, AntBoundsAreInclusiveAndRequireFiniteState) {
  auto env = Make("Ant-v4");
  EXPECT_TRUE(HealthyWith(*env, -1, 0));
  EXPECT_TRUE(HealthyWith(*env, 2, 0.2));  // 0.2 <= z <= 1.0
  EXPECT_FALSE(HealthyWith(*env, 2, 0.2 - kEps));
  EXPECT_TRUE(HealthyWith(*env, 2, 1.0));
  EXPECT_FALSE(HealthyWith(*env, 2, 1.0 + kEps));
  EXPECT_FALSE(HealthyWith(*env, -1, 0, 3, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(HealthyWith(*env, 7, std::numeric_limits<double>::quiet_NaN()));
}

TEST(EnvHealth, HumanoidBoundsAreStrict) {
  auto env = Make("Humanoid-v4");
  EXPECT_TRUE(HealthyWith(*env, -1, 0));
  EXPECT_FALSE(HealthyWith(*env, 2, 1.0));
  EXPECT_TRUE(HealthyWith(*env, 2, 1.0 + kEps));
  EXPECT_FALSE(HealthyWith(*env, 2, 2.0));
  EXPECT_TRUE(HealthyWith(*env, 2, 2.0 - kEps));
}

TEST(EnvHealth, V4PaysTheHealthyRewardOnTheTerminatingStep) {
  for (bool terminate : {true, false}) {
    SCOPED_TRACE(terminate);
    TaskOptions o;
    o.terminate_when_unhealthy = terminate;
    auto env = Make("Hopper-v4", o);
    const mjModel* m = env->model();
    std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq), qvel = Zeros(m->nv), obs(11), action = Zeros(3);
    qpos[2] = 0.5;  // tilted beyond the angle bound: unhealthy after the step too
    env->SetState(qpos.data(), qvel.data(), obs.data());
    StepResult r = env->Step(action.data(), obs.data());
    EXPECT_FALSE(env->IsHealthy());
    EXPECT_EQ(r.terminated, terminate);
    EXPECT_EQ(r.terms.healthy, terminate ? 1.0 : 0.0);
    EXPECT_FALSE(r.truncated);
  }
}

TEST(EnvEpisodes, TruncatesAtStep1000WithoutTermination) {
  for (const char* name : {"HalfCheetah-v4", "Swimmer-v4"}) {
    SCOPED_TRACE(name);
    auto env = Make(name);
    std::vector<double> obs(env->spec().obs_dim), action = Zeros(env->spec().action_dim);
    env->Reset(uint64_t{1}, obs.data());
    for (int t = 1; t <= 1000; ++t) {
      StepResult r = env->Step(action.data(), obs.data());
      EXPECT_FALSE(r.terminated);
      ASSERT_EQ(r.truncated, t == 1000) << "step " << t;
    }
    EXPECT_EQ(env->elapsed_steps(), 1000);
    env->Reset(uint64_t{2}, obs.data());  // reset after done works
    EXPECT_EQ(env->elapsed_steps(), 0);
    StepResult r = env->Step(action.data(), obs.data());
    EXPECT_FALSE(r.done());
    EXPECT_EQ(env->elapsed_steps(), 1);
  }
}

TEST(EnvEpisodes, HopperWithoutTerminationRunsToTheTimeLimit) {
  TaskOptions o;
  o.terminate_when_unhealthy = false;
  o.max_episode_steps = 300;
  auto env = Make("Hopper-v4", o);
  EXPECT_EQ(env->spec().max_episode_steps, 300);
  std::vector<double> obs(11), action = {1.0, -1.0, 1.0};
  env->Reset(uint64_t{1}, obs.data());
  StepResult r;
  for (int t = 1; t <= 300; ++t) {
    r = env->Step(action.data(), obs.data());
    EXPECT_FALSE(r.terminated);
    if (t < 300) {
      ASSERT_FALSE(r.truncated);
    }
  }
  EXPECT_TRUE(r.truncated);
}

TEST(EnvEpisodes, TerminatedEpisodeCanBeReset) {
  auto env = Make("Hopper-v4");
  std::vector<double> obs(11), action = {1.0, 1.0, -1.0};
  env->Reset(uint64_t{1}, obs.data());
  bool terminated = false;
  for (int t = 0; t < 1000 && !terminated; ++t) terminated = env->Step(action.data(), obs.data()).terminated;
  ASSERT_TRUE(terminated);
  env->Reset(uint64_t{1}, obs.data());
  EXPECT_TRUE(env->IsHealthy());
  EXPECT_FALSE(env->Step(action.data(), obs.data()).done());
}

std::vector<double> Trajectory(const std::string& name, uint64_t seed, int steps) {
  auto env = Make(name);
  std::vector<double> out, obs(env->spec().obs_dim), action(env->spec().action_dim);
  env->Reset(seed, obs.data());
  out.insert(out.end(), obs.begin(), obs.end());
  Rng rng(99);
  for (int t = 0; t < steps; ++t) {
    for (double& a : action) a = rng.Uniform(-0.4, 0.4);
    StepResult r = env->Step(action.data(), obs.data());
    out.insert(out.end(), obs.begin(), obs.end());
    out.push_back(r.reward);
    if (r.done()) break;
  }
  return out;
}

TEST(EnvDeterminism, SameSeedSameTrajectory) {
  for (const SpecRow& row : kSpecTable) {
    SCOPED_TRACE(row.name);
    EXPECT_EQ(Trajectory(row.name, 11, 50), Trajectory(row.name, 11, 50));
    EXPECT_NE(Trajectory(row.name, 11, 5), Trajectory(row.name, 12, 5));
  }
}

TEST(EnvDeterminism, ResetNoiseStaysWithinItsScale) {
  for (const SpecRow& row : kSpecTable) {
    SCOPED_TRACE(row.name);
    auto a = Make(row.name);
    auto b = Make(row.name);
    const mjModel* m = a->model();
    const double s = a->params().reset_noise_scale;
    const bool normal = a->params().qvel_noise == Noise::kNormal;
    std::vector<double> oa(a->spec().obs_dim), ob(b->spec().obs_dim);
    a->Reset(uint64_t{100}, oa.data());
    b->Reset(uint64_t{101}, ob.data());
    EXPECT_NE(oa, ob);
    for (MujocoEnv* e : {a.get(), b.get()}) {
      double qpos_spread = 0.0, qvel_spread = 0.0;
      for (int i = 0; i < m->nq; ++i) {
        EXPECT_LE(std::fabs(e->qpos()[i] - m->qpos0[i]), s);
        qpos_spread = std::max(qpos_spread, std::fabs(e->qpos()[i] - m->qpos0[i]));
      }
      for (int i = 0; i < m->nv; ++i) {
        EXPECT_LE(std::fabs(e->qvel()[i]), normal ? 6 * s : s);
        qvel_spread = std::max(qvel_spread, std::fabs(e->qvel()[i]));
      }
      EXPECT_GT(qpos_spread, 0.1 * s);  // the noise is really there
      EXPECT_GT(qvel_spread, 0.1 * s);
    }
  }
}

TEST(EnvObservation, HopperLayoutClipsVelocities) {
  auto env = Make("Hopper-v4");
  const mjModel* m = env->model();
  std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq), qvel = {20.0, -20.0, 3.0, 0.0, 0.0, 0.0}, obs(11);
  qpos[0] = 0.3;
  env->SetState(qpos.data(), qvel.data(), obs.data());
  for (int i = 1; i < 6; ++i) EXPECT_EQ(obs[i - 1], qpos[i]);
  EXPECT_EQ(obs[5], 10.0);
  EXPECT_EQ(obs[6], -10.0);
  EXPECT_EQ(obs[7], 3.0);
}

TEST(EnvObservation, HumanoidFeetContactsShowInCfrcExt) {
  auto env = Make("Humanoid-v4");
  const mjModel* m = env->model();
  std::vector<double> obs(376), action = Zeros(17);
  env->Reset(uint64_t{0}, obs.data());
  const int cfrc = 22 + 23 + 140 + 84 + 23;
  for (int i = cfrc; i < 376; ++i) EXPECT_EQ(obs[i], 0.0);  // reset: no post-constraint pass yet
  const int feet[2] = {mj_name2id(m, mjOBJ_BODY, "right_foot"), mj_name2id(m, mjOBJ_BODY, "left_foot")};
  bool seen[2] = {false, false};
  for (int t = 0; t < 60 && !(seen[0] && seen[1]); ++t) {
    env->Step(action.data(), obs.data());
    for (int f = 0; f < 2; ++f) {
      double norm = 0.0;
      for (int k = 0; k < 6; ++k) norm += std::fabs(obs[cfrc + 6 * feet[f] + k]);
      seen[f] = seen[f] || norm > 0.0;
    }
    for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[cfrc + k], 0.0);  // the world body's row
  }
  EXPECT_TRUE(seen[0]);
  EXPECT_TRUE(seen[1]);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(obs[22 + 23 + 140 + 84 + k], 0.0);  // free joint: no actuator force
}

TEST(EnvObservation, PositionsAreReadStaleAfterStepping) {
  // v4 reads xpos as left by the last substep's forward pass; a fresh mj_kinematics would move it.
  auto env = Make("Ant-v4");
  std::vector<double> obs(27), action(8, 1.0);
  env->Reset(uint64_t{4}, obs.data());
  StepResult r = env->Step(action.data(), obs.data());
  const int torso = mj_name2id(env->model(), mjOBJ_BODY, "torso");
  EXPECT_EQ(r.x_position, env->data()->xpos[3 * torso]);
  mj_kinematics(env->model(), env->data());
  EXPECT_NE(r.x_position, env->data()->xpos[3 * torso]);
}

TEST(EnvVector, StepsEachInstanceLikeASingleEnvWithoutAllocating) {
  StatusOr<std::unique_ptr<VectorEnv>> made = VectorEnv::Make("Hopper-v4", 3);
  ASSERT_TRUE(made.ok());
  VectorEnv& vec = **made;
  auto single = Make("Hopper-v4");
  std::vector<double> obs(3 * 11), actions(3 * 3), single_obs(11);
  std::vector<StepResult> results(3);
  for (int i = 0; i < 3; ++i) vec.Reset(i, uint64_t(i + 20), obs.data());
  single->Reset(uint64_t{21}, single_obs.data());
  Rng rng(1);
  const int64_t before = testing::Allocations();
  for (int t = 0; t < 100; ++t) {
    for (double& a : actions) a = rng.Uniform(-1.0, 1.0);
    bool was_done = vec.done(1);
    vec.Step(actions.data(), obs.data(), results.data());
    if (!was_done) {
      StepResult r = single->Step(actions.data() + 3, single_obs.data());
      EXPECT_EQ(r.reward, results[1].reward);
      for (int k = 0; k < 11; ++k) EXPECT_EQ(single_obs[k], obs[11 + k]);
    }
  }
  EXPECT_EQ(testing::Allocations() - before, 0) << "allocations while stepping";
  EXPECT_TRUE(vec.done(1));  // random actions topple a hopper within 100 steps
}

}  // namespace
}  // namespace lcerl::env
