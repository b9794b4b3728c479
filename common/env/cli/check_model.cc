// lcerl-env check-model: is a shipped model the same physical figure as a reference MJCF file?
// Compares the compiled models field by field (every array that enters the dynamics) and then a rollout of both
// envs from the same reset state with the same random actions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/env/cli/commands.h"
#include "common/env/mujoco_env.h"
#include "common/env/registry.h"
#include "common/util/args.h"
#include "common/util/log.h"

namespace lcerl::env::cli {

namespace {

struct Report {
  int mismatched = 0;
  double worst = 0.0;
  std::vector<std::string> lines;

  template <typename T>
  void Field(const char* name, const T* a, const T* b, int n, double tolerance) {
    double diff = 0.0;
    for (int i = 0; i < n; ++i) diff = std::max(diff, std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i])));
    worst = std::max(worst, diff);
    if (diff > tolerance) {
      ++mismatched;
      lines.push_back(std::string("MISMATCH ") + name + " max |diff| = " + FormatDouble(diff));
    }
  }
  void Size(const char* name, int a, int b) {
    if (a != b) {
      ++mismatched;
      lines.push_back(std::string("MISMATCH ") + name + ": " + std::to_string(a) + " vs " + std::to_string(b));
    }
  }
};

// Field-by-field comparison of what MuJoCo simulates with (not names, colours or cameras).
Report CompareCompiled(const mjModel& a, const mjModel& b, double tol) {
  Report r;
#define LCERL_SIZE(f) r.Size(#f, a.f, b.f)
  LCERL_SIZE(nq); LCERL_SIZE(nv); LCERL_SIZE(nu); LCERL_SIZE(na); LCERL_SIZE(nbody); LCERL_SIZE(njnt);
  LCERL_SIZE(ngeom); LCERL_SIZE(ntendon); LCERL_SIZE(neq); LCERL_SIZE(nstack);
#undef LCERL_SIZE
  if (r.mismatched > 0) return r;
#define LCERL_OPT(f) r.Field("opt." #f, &a.opt.f, &b.opt.f, 1, tol)
  LCERL_OPT(timestep); LCERL_OPT(integrator); LCERL_OPT(solver); LCERL_OPT(iterations); LCERL_OPT(density);
  LCERL_OPT(viscosity); LCERL_OPT(impratio); LCERL_OPT(tolerance); LCERL_OPT(cone); LCERL_OPT(jacobian);
  LCERL_OPT(disableflags); LCERL_OPT(enableflags); LCERL_OPT(noslip_iterations); LCERL_OPT(mpr_iterations);
  r.Field("opt.gravity", a.opt.gravity, b.opt.gravity, 3, tol);
  r.Field("opt.wind", a.opt.wind, b.opt.wind, 3, tol);
#undef LCERL_OPT
#define LCERL_ARRAY(f, n) r.Field(#f, a.f, b.f, (n), tol)
  LCERL_ARRAY(qpos0, a.nq); LCERL_ARRAY(qpos_spring, a.nq);
  LCERL_ARRAY(body_parentid, a.nbody); LCERL_ARRAY(body_pos, 3 * a.nbody); LCERL_ARRAY(body_quat, 4 * a.nbody);
  LCERL_ARRAY(body_ipos, 3 * a.nbody); LCERL_ARRAY(body_iquat, 4 * a.nbody); LCERL_ARRAY(body_mass, a.nbody);
  LCERL_ARRAY(body_inertia, 3 * a.nbody); LCERL_ARRAY(body_jntnum, a.nbody); LCERL_ARRAY(body_geomnum, a.nbody);
  LCERL_ARRAY(jnt_type, a.njnt); LCERL_ARRAY(jnt_bodyid, a.njnt); LCERL_ARRAY(jnt_limited, a.njnt);
  LCERL_ARRAY(jnt_pos, 3 * a.njnt); LCERL_ARRAY(jnt_axis, 3 * a.njnt); LCERL_ARRAY(jnt_stiffness, a.njnt);
  LCERL_ARRAY(jnt_range, 2 * a.njnt); LCERL_ARRAY(jnt_margin, a.njnt); LCERL_ARRAY(jnt_solref, mjNREF * a.njnt);
  LCERL_ARRAY(jnt_solimp, mjNIMP * a.njnt);
  LCERL_ARRAY(dof_damping, a.nv); LCERL_ARRAY(dof_armature, a.nv); LCERL_ARRAY(dof_frictionloss, a.nv);
  LCERL_ARRAY(geom_type, a.ngeom); LCERL_ARRAY(geom_bodyid, a.ngeom); LCERL_ARRAY(geom_contype, a.ngeom);
  LCERL_ARRAY(geom_conaffinity, a.ngeom); LCERL_ARRAY(geom_condim, a.ngeom); LCERL_ARRAY(geom_priority, a.ngeom);
  LCERL_ARRAY(geom_size, 3 * a.ngeom); LCERL_ARRAY(geom_pos, 3 * a.ngeom); LCERL_ARRAY(geom_quat, 4 * a.ngeom);
  LCERL_ARRAY(geom_friction, 3 * a.ngeom); LCERL_ARRAY(geom_margin, a.ngeom); LCERL_ARRAY(geom_gap, a.ngeom);
  LCERL_ARRAY(geom_solmix, a.ngeom); LCERL_ARRAY(geom_solref, mjNREF * a.ngeom);
  LCERL_ARRAY(geom_solimp, mjNIMP * a.ngeom); LCERL_ARRAY(geom_rbound, a.ngeom);
  LCERL_ARRAY(actuator_trntype, a.nu); LCERL_ARRAY(actuator_trnid, 2 * a.nu); LCERL_ARRAY(actuator_gear, 6 * a.nu);
  LCERL_ARRAY(actuator_dyntype, a.nu); LCERL_ARRAY(actuator_gaintype, a.nu); LCERL_ARRAY(actuator_biastype, a.nu);
  LCERL_ARRAY(actuator_gainprm, mjNGAIN * a.nu); LCERL_ARRAY(actuator_biasprm, mjNBIAS * a.nu);
  LCERL_ARRAY(actuator_ctrllimited, a.nu); LCERL_ARRAY(actuator_ctrlrange, 2 * a.nu);
  LCERL_ARRAY(actuator_forcelimited, a.nu);
#undef LCERL_ARRAY
  return r;
}

double MaxDiff(std::span<const double> a, std::span<const double> b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

}  // namespace

int CheckModel(int argc, char** argv) {
  std::string task, reference, log_level = "info";
  int64_t steps = 1000, seed = 0;
  double tolerance = 1e-12;
  ArgParser parser("lcerl-env check-model", "Compare a task's shipped model with a reference MJCF file.");
  parser.AddString("task", &task, "task name, e.g. Hopper-v4 (required)");
  parser.AddString("reference", &reference, "reference MJCF file (required)");
  parser.AddInt("steps", &steps, "env steps of the comparison rollout (resets both envs on done)");
  parser.AddInt("seed", &seed, "seed of the reset noise and the random actions");
  parser.AddDouble("tolerance", &tolerance, "largest accepted |difference| of a compiled field");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(parser, "lcerl-env check-model", argc, argv)) return *exit_code;
  if (task.empty()) return UsageError("lcerl-env check-model", Status::InvalidArgument("--task is required"));
  if (reference.empty()) return UsageError("lcerl-env check-model", Status::InvalidArgument("--reference is required"));
  if (!IsRegisteredTask(task)) return UsageError("lcerl-env check-model", Status::NotFound("unknown task " + task));
  if (steps < 0) return UsageError("lcerl-env check-model", Status::InvalidArgument("--steps must be >= 0"));
  if (Status s = InitLogging("env", log_level); !s.ok()) return UsageError("lcerl-env check-model", s);

  TaskOptions ref_options;
  ref_options.model_file = reference;
  auto ours = MakeEnv(task);
  auto ref = MakeEnv(task, ref_options);
  if (!ours.ok() || !ref.ok()) {
    spdlog::error("{}", (!ours.ok() ? ours.status() : ref.status()).ToString());
    return 1;
  }
  auto* mx = dynamic_cast<MujocoEnv*>(ours->get());
  auto* my = dynamic_cast<MujocoEnv*>(ref->get());
  if (mx == nullptr || my == nullptr) {
    spdlog::error("{} is not a MuJoCo task", task);
    return 1;
  }
  const mjModel* a = mx->model();
  const mjModel* b = my->model();

  Report report = CompareCompiled(*a, *b, tolerance);
  std::printf("task %s (shipped model vs reference %s)\n", task.c_str(), reference.c_str());
  std::printf("nq %d %d | nv %d %d | nu %d %d | nbody %d %d | ngeom %d %d | njnt %d %d\n", a->nq, b->nq, a->nv, b->nv,
              a->nu, b->nu, a->nbody, b->nbody, a->ngeom, b->ngeom, a->njnt, b->njnt);
  double mass_a = 0, mass_b = 0;
  for (int i = 0; i < a->nbody; ++i) mass_a += a->body_mass[i];
  for (int i = 0; i < b->nbody; ++i) mass_b += b->body_mass[i];
  std::printf("total mass %s %s | timestep %s %s | integrator %d %d\n", FormatDouble(mass_a).c_str(),
              FormatDouble(mass_b).c_str(), FormatDouble(a->opt.timestep).c_str(),
              FormatDouble(b->opt.timestep).c_str(), a->opt.integrator, b->opt.integrator);
  for (const std::string& line : report.lines) std::printf("%s\n", line.c_str());
  std::printf("compiled fields: %s (largest |diff| %s, tolerance %s)\n", report.mismatched == 0 ? "MATCH" : "DIFFER",
              FormatDouble(report.worst).c_str(), FormatDouble(tolerance).c_str());
  if (report.mismatched > 0) return 1;

  // Rollout: both envs from the same reset state, the same random actions.
  Env& x = **ours;
  Env& y = **ref;
  const TaskSpec& spec = x.spec();
  std::vector<double> ox(spec.obs_dim), oy(spec.obs_dim), action(spec.action_dim);
  Rng actions = Rng::Stream(seed, "check-model-actions");
  uint64_t episode = 0;
  x.Reset(Rng::Stream(seed, "env-reset", episode).NextU64(), ox.data());
  y.Reset(Rng::Stream(seed, "env-reset", episode).NextU64(), oy.data());
  double d_obs = MaxDiff(ox, oy), d_state = 0, d_reward = 0;
  int done_mismatch = 0, episodes = 1;
  for (int64_t t = 0; t < steps; ++t) {
    for (int i = 0; i < spec.action_dim; ++i) action[i] = actions.Uniform(spec.action_low[i], spec.action_high[i]);
    StepResult rx = x.Step(action.data(), ox.data());
    StepResult ry = y.Step(action.data(), oy.data());
    d_obs = std::max(d_obs, MaxDiff(ox, oy));
    d_state = std::max({d_state, MaxDiff(x.qpos(), y.qpos()), MaxDiff(x.qvel(), y.qvel())});
    d_reward = std::max(d_reward, std::fabs(rx.reward - ry.reward));
    if (rx.done() != ry.done()) ++done_mismatch;
    if (rx.done() || ry.done()) {
      ++episode;
      ++episodes;
      x.Reset(Rng::Stream(seed, "env-reset", episode).NextU64(), ox.data());
      y.Reset(Rng::Stream(seed, "env-reset", episode).NextU64(), oy.data());
    }
  }
  bool ok = d_obs <= 1e-6 && d_state <= 1e-6 && d_reward <= 1e-6 && done_mismatch == 0;
  std::printf("rollout %lld steps (%d episodes): max |obs diff| %s, max |qpos/qvel diff| %s, max |reward diff| %s, "
              "done mismatches %d: %s\n",
              static_cast<long long>(steps), episodes, FormatDouble(d_obs).c_str(), FormatDouble(d_state).c_str(),
              FormatDouble(d_reward).c_str(), done_mismatch, ok ? "MATCH" : "DIFFER");
  return ok ? 0 : 1;
}

}  // namespace lcerl::env::cli
