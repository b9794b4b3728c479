// lcerl-env bench: env steps/s of one instance on one core, beside the raw physics limit of the same work.
// The raw limit replays exactly the env run's physics with plain MuJoCo calls (the same reset states, the same
// random actions held for frame_skip mj_steps, the same episode boundaries) and divides the mj_step rate by
// frame_skip; the gap between the two is the env layer's own cost (observation, reward, mj_rnePostConstraint).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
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

using Clock = std::chrono::steady_clock;

struct Workload {
  int64_t steps;
  int action_dim;
  std::vector<double> actions;        // [kActionBank x action_dim], cycled
  std::vector<int64_t> episode_ends;  // env steps at which an episode ended (recorded by the env run)
  std::vector<double> starts;         // per episode: qpos then qvel after reset
};

constexpr int kActionBank = 4096;

double RunEnv(Env& env, Workload& w, int nq, int nv, bool record) {
  std::vector<double> obs(env.spec().obs_dim);
  uint64_t episode = 0;
  auto reset = [&] {
    Rng rng = Rng::Stream(12345, "bench-reset", episode++);
    env.Reset(rng, obs.data());
    if (record) {
      w.starts.insert(w.starts.end(), env.qpos().begin(), env.qpos().end());
      w.starts.insert(w.starts.end(), env.qvel().begin(), env.qvel().end());
    }
  };
  if (record) {
    w.episode_ends.clear();
    w.starts.clear();
    w.episode_ends.reserve(w.steps + 1);
    w.starts.reserve((w.steps + 1) * (nq + nv));
  }
  auto t0 = Clock::now();
  reset();
  for (int64_t t = 0; t < w.steps; ++t) {
    const double* a = &w.actions[(t % kActionBank) * w.action_dim];
    if (env.Step(a, obs.data()).done()) {
      if (record) w.episode_ends.push_back(t + 1);
      reset();
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double RunRaw(const mjModel* m, mjData* d, int frame_skip, const Workload& w) {
  size_t episode = 0, next_end = 0;
  const int nq = m->nq, nv = m->nv;
  auto reset = [&] {
    mj_resetData(m, d);
    std::memcpy(d->qpos, &w.starts[episode * (nq + nv)], sizeof(double) * nq);
    std::memcpy(d->qvel, &w.starts[episode * (nq + nv) + nq], sizeof(double) * nv);
    mj_forward(m, d);
    ++episode;
  };
  auto t0 = Clock::now();
  reset();
  for (int64_t t = 0; t < w.steps; ++t) {
    std::memcpy(d->ctrl, &w.actions[(t % kActionBank) * w.action_dim], sizeof(double) * w.action_dim);
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    if (next_end < w.episode_ends.size() && w.episode_ends[next_end] == t + 1) {
      ++next_end;
      reset();
    }
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int Bench(int argc, char** argv) {
  const char* kProgram = "lcerl-env bench";
  std::string task, log_level = "info";
  int64_t steps = 5000, repeats = 3;
  bool json = false;
  ArgParser parser(kProgram, "Env steps/s on one core and the raw physics limit (mj_step rate / frame skip).");
  parser.AddString("task", &task, "task name, e.g. Hopper-v4 (required)");
  parser.AddInt("steps", &steps, "env steps per timed run");
  parser.AddInt("repeats", &repeats, "timed runs of each kind, interleaved; the best of each is reported");
  parser.AddBool("json", &json, "print one JSON object instead of a line of text");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(parser, kProgram, argc, argv)) return *exit_code;
  if (task.empty()) return UsageError(kProgram, Status::InvalidArgument("--task is required"));
  if (!IsRegisteredTask(task)) return UsageError(kProgram, Status::InvalidArgument("--task: unknown task '" + task + "'"));
  if (steps <= 0) return UsageError(kProgram, Status::InvalidArgument("--steps must be positive"));
  if (repeats <= 0) return UsageError(kProgram, Status::InvalidArgument("--repeats must be positive"));
  if (Status s = InitLogging("env", log_level); !s.ok()) return UsageError(kProgram, s);

  StatusOr<std::unique_ptr<Env>> made = MakeEnv(task);
  if (!made.ok()) {
    spdlog::error("{}", made.status().ToString());
    return 1;
  }
  auto* env = dynamic_cast<MujocoEnv*>(made->get());
  if (env == nullptr)  // MEMG-v0: no physics, so no raw limit to compare with
    return UsageError(kProgram, Status::InvalidArgument("--task " + task + ": bench measures MuJoCo tasks only"));
  const TaskSpec& spec = env->spec();
  const mjModel* m = env->model();
  mjData* raw = mj_makeData(m);

  Workload w{steps, spec.action_dim, {}, {}, {}};
  Rng rng = Rng::Stream(12345, "bench-actions");
  w.actions.resize(static_cast<size_t>(kActionBank) * spec.action_dim);
  for (int i = 0; i < kActionBank; ++i)
    for (int j = 0; j < spec.action_dim; ++j)
      w.actions[i * spec.action_dim + j] = rng.Uniform(spec.action_low[j], spec.action_high[j]);

  RunEnv(*env, w, m->nq, m->nv, /*record=*/true);  // warm-up, and the workload the raw loop replays
  double best_env = 1e300, best_raw = 1e300;
  for (int64_t r = 0; r < repeats; ++r) {
    best_env = std::min(best_env, RunEnv(*env, w, m->nq, m->nv, false));
    best_raw = std::min(best_raw, RunRaw(m, raw, spec.frame_skip, w));
  }
  mj_deleteData(raw);
  const double env_rate = steps / best_env, raw_rate = steps / best_raw;
  spdlog::info("{}: {} episodes in {} steps", task, w.episode_ends.size() + 1, steps);
  if (json) {
    std::printf("{\"task\":\"%s\",\"env_steps_per_s\":%s,\"raw_limit_steps_per_s\":%s,\"ratio\":%s,\"steps\":%lld,"
                "\"frame_skip\":%d}\n",
                task.c_str(), FormatDouble(env_rate).c_str(), FormatDouble(raw_rate).c_str(),
                FormatDouble(env_rate / raw_rate).c_str(), static_cast<long long>(steps), spec.frame_skip);
  } else {
    std::printf("%s: %.0f env steps/s, raw limit %.0f steps/s (mj_step %.0f/s / frame_skip %d): %.1f %%\n",
                task.c_str(), env_rate, raw_rate, raw_rate * spec.frame_skip, spec.frame_skip,
                100.0 * env_rate / raw_rate);
  }
  return 0;
}

}  // namespace lcerl::env::cli
