// lcerl-env rollout: a seeded episode (or N steps across resets) written row by row in full precision, so that
// the same actions can be replayed in another implementation (e.g. Gymnasium) and compared.
// Row 0 of each episode is the state after reset (no action, reward 0); rows are JSON lines or CSV.
#include <cstdio>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/env/cli/commands.h"
#include "common/env/registry.h"
#include "common/util/args.h"
#include "common/util/log.h"

namespace lcerl::env::cli {

namespace {

void AppendJsonArray(std::string& out, std::span<const double> v) {
  out += '[';
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    out += FormatDouble(v[i]);
  }
  out += ']';
}

// CSV keeps one column per number: action_0.., obs_0.., qpos_0.., qvel_0.. .
void AppendCsvCells(std::string& out, std::span<const double> v, size_t width) {
  for (size_t i = 0; i < width; ++i) {
    out += ',';
    if (i < v.size()) out += FormatDouble(v[i]);
  }
}

struct Row {
  int64_t step;
  std::span<const double> action;  // empty on a reset row
  const StepResult* result;        // nullptr on a reset row
  std::span<const double> obs, qpos, qvel;
};

std::string JsonRow(const Row& r) {
  static const StepResult kNone;
  const StepResult& s = r.result ? *r.result : kNone;
  std::string out = "{\"step\":" + std::to_string(r.step) + ",\"action\":";
  if (r.action.empty()) out += "null"; else AppendJsonArray(out, r.action);
  out += ",\"reward\":" + FormatDouble(s.reward);
  out += ",\"reward_terms\":{\"forward\":" + FormatDouble(s.terms.forward) +
         ",\"control\":" + FormatDouble(s.terms.control) + ",\"contact\":" + FormatDouble(s.terms.contact) +
         ",\"healthy\":" + FormatDouble(s.terms.healthy) + "}";
  out += std::string(",\"terminated\":") + (s.terminated ? "true" : "false");
  out += std::string(",\"truncated\":") + (s.truncated ? "true" : "false");
  // The reset row has no step, hence no position/velocity of a step: null rather than a made-up 0.
  if (r.result) {
    out += ",\"x_position\":" + FormatDouble(s.x_position) + ",\"x_velocity\":" + FormatDouble(s.x_velocity);
  } else {
    out += ",\"x_position\":null,\"x_velocity\":null";
  }
  out += ",\"obs\":";
  AppendJsonArray(out, r.obs);
  out += ",\"qpos\":";
  AppendJsonArray(out, r.qpos);
  out += ",\"qvel\":";
  AppendJsonArray(out, r.qvel);
  return out + "}\n";
}

std::string CsvHeader(const TaskSpec& spec) {
  std::string h = "step,reward,reward_forward,reward_control,reward_contact,reward_healthy,terminated,truncated,"
                  "x_position,x_velocity";
  for (int i = 0; i < spec.action_dim; ++i) h += ",action_" + std::to_string(i);
  for (int i = 0; i < spec.obs_dim; ++i) h += ",obs_" + std::to_string(i);
  for (int i = 0; i < spec.nq; ++i) h += ",qpos_" + std::to_string(i);
  for (int i = 0; i < spec.nv; ++i) h += ",qvel_" + std::to_string(i);
  return h + "\n";
}

std::string CsvRow(const Row& r, const TaskSpec& spec) {
  static const StepResult kNone;
  const StepResult& s = r.result ? *r.result : kNone;
  std::string out = std::to_string(r.step) + "," + FormatDouble(s.reward) + "," + FormatDouble(s.terms.forward) + "," +
                    FormatDouble(s.terms.control) + "," + FormatDouble(s.terms.contact) + "," +
                    FormatDouble(s.terms.healthy) + "," + (s.terminated ? "1" : "0") + "," +
                    (s.truncated ? "1" : "0") + "," + (r.result ? FormatDouble(s.x_position) : "") + "," +
                    (r.result ? FormatDouble(s.x_velocity) : "");
  AppendCsvCells(out, r.action, spec.action_dim);
  AppendCsvCells(out, r.obs, spec.obs_dim);
  AppendCsvCells(out, r.qpos, spec.nq);
  AppendCsvCells(out, r.qvel, spec.nv);
  return out + "\n";
}

}  // namespace

int Rollout(int argc, char** argv) {
  const char* kProgram = "lcerl-env rollout";
  std::string task, policy = "random", format = "jsonl", log_level = "warn";
  int64_t seed = 0, steps = -1;
  std::vector<std::string> options_text;
  ArgParser parser(kProgram, "One seeded rollout, every step in full precision (row 0 = state after reset).");
  parser.AddString("task", &task, "task name, e.g. Hopper-v4 (required)");
  parser.AddInt("seed", &seed, "seed of the reset noise (stream 'env-reset', episode index) and of the policy");
  parser.AddInt("steps", &steps, "env steps to take, resetting after each episode end; -1 = one episode");
  parser.AddString("policy", &policy, "random (uniform in the action bounds) | zero");
  parser.AddString("format", &format, "jsonl | csv");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(parser, kProgram, argc, argv)) return *exit_code;
  if (task.empty()) return UsageError(kProgram, Status::InvalidArgument("--task is required"));
  if (!IsRegisteredTask(task)) {
    std::string known;
    for (const std::string& n : RegisteredTaskNames()) known += (known.empty() ? "" : ", ") + n;
    return UsageError(kProgram, Status::InvalidArgument("--task: unknown task '" + task + "' (known: " + known + ")"));
  }
  if (policy != "random" && policy != "zero")
    return UsageError(kProgram, Status::InvalidArgument("--policy must be random or zero, not '" + policy + "'"));
  if (format != "jsonl" && format != "csv")
    return UsageError(kProgram, Status::InvalidArgument("--format must be jsonl or csv, not '" + format + "'"));
  if (steps < -1) return UsageError(kProgram, Status::InvalidArgument("--steps must be >= 0 (or -1)"));
  if (Status s = InitLogging("env", log_level); !s.ok()) return UsageError(kProgram, s);

  StatusOr<std::unique_ptr<Env>> made = MakeEnv(task);
  if (!made.ok()) {
    spdlog::error("{}", made.status().ToString());
    return 1;
  }
  Env& env = **made;
  const TaskSpec& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), action(spec.action_dim, 0.0);
  Rng policy_rng = Rng::Stream(seed, "rollout-policy");
  uint64_t episode = 0;
  auto reset = [&] {
    Rng reset_rng = Rng::Stream(seed, "env-reset", episode);
    env.Reset(reset_rng, obs.data());
  };
  auto emit = [&](const Row& row) {
    std::string line = format == "jsonl" ? JsonRow(row) : CsvRow(row, spec);
    std::fwrite(line.data(), 1, line.size(), stdout);
  };
  if (format == "csv") std::fputs(CsvHeader(spec).c_str(), stdout);
  reset();
  emit({0, {}, nullptr, obs, env.qpos(), env.qvel()});
  const int64_t total = steps < 0 ? spec.max_episode_steps : steps;
  for (int64_t t = 1; t <= total; ++t) {
    if (policy == "random")
      for (int i = 0; i < spec.action_dim; ++i) action[i] = policy_rng.Uniform(spec.action_low[i], spec.action_high[i]);
    StepResult r = env.Step(action.data(), obs.data());
    emit({env.elapsed_steps(), action, &r, obs, env.qpos(), env.qvel()});
    if (r.done()) {
      if (steps < 0 || t == total) break;
      ++episode;
      reset();
      emit({0, {}, nullptr, obs, env.qpos(), env.qvel()});
    }
  }
  if (std::fflush(stdout) != 0) {
    spdlog::error("cannot write the rollout to stdout");
    return 1;
  }
  return 0;
}

}  // namespace lcerl::env::cli
