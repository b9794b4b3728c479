// lcerl-env rollout: a seeded episode (or N steps across resets) written row by row in full precision, so that
// the same actions can be replayed in another implementation (e.g. Gymnasium) and compared.
// Row 0 of each episode is the state after reset (no action, reward 0); rows are JSON lines or CSV. The reward's
// terms are the task's own: forward/control/contact/healthy for locomotion, cost/carbon/unmet for MEMG-v0.
#include <cstdio>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "common/env/cli/commands.h"
#include "common/env/memg/memg_env.h"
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

// The reward's terms as the task defines them, each in the reward's own units: locomotion tasks pay a forward
// and a healthy reward and charge control and contact costs; MEMG-v0 charges the hour's energy cost, its carbon
// at carbon_price_per_kg and the unmet energy at unmet_penalty_per_kwh, all over reward_scale (reward = -sum).
struct RewardTerm {
  const char* name;
  double value;
};
std::vector<RewardTerm> TermsOf(const Env& env, const StepResult* s) {
  if (const auto* memg = dynamic_cast<const memg::MemgEnv*>(&env)) {
    const memg::MemgRewardTerms t = s ? memg::RewardTermsOf(memg->params(), memg->last_step()) : memg::MemgRewardTerms{};
    return {{"cost", t.cost}, {"carbon", t.carbon}, {"unmet", t.unmet}};
  }
  static const StepResult kNone;
  const RewardTerms& t = (s ? *s : kNone).terms;
  return {{"forward", t.forward}, {"control", t.control}, {"contact", t.contact}, {"healthy", t.healthy}};
}

// Locomotion tasks report where the body went; MEMG-v0 has no body.
bool HasPosition(const Env& env) { return dynamic_cast<const memg::MemgEnv*>(&env) == nullptr; }

struct Row {
  int64_t step;
  std::span<const double> action;  // empty on a reset row
  const StepResult* result;        // nullptr on a reset row
  std::span<const double> obs, qpos, qvel;
};

std::string JsonRow(const Env& env, const Row& r) {
  static const StepResult kNone;
  const StepResult& s = r.result ? *r.result : kNone;
  std::string out = "{\"step\":" + std::to_string(r.step) + ",\"action\":";
  if (r.action.empty()) out += "null"; else AppendJsonArray(out, r.action);
  out += ",\"reward\":" + FormatDouble(s.reward);
  out += ",\"reward_terms\":{";
  const char* separator = "";
  for (const RewardTerm& term : TermsOf(env, r.result)) {
    out += std::string(separator) + "\"" + term.name + "\":" + FormatDouble(term.value);
    separator = ",";
  }
  out += "}";
  out += std::string(",\"terminated\":") + (s.terminated ? "true" : "false");
  out += std::string(",\"truncated\":") + (s.truncated ? "true" : "false");
  // The reset row has no step, hence no position/velocity of a step: null rather than a made-up 0.
  if (r.result && HasPosition(env)) {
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

std::string CsvHeader(const Env& env) {
  const TaskSpec& spec = env.spec();
  std::string h = "step,reward";
  for (const RewardTerm& term : TermsOf(env, nullptr)) h += std::string(",reward_") + term.name;
  h += ",terminated,truncated,x_position,x_velocity";
  for (int i = 0; i < spec.action_dim; ++i) h += ",action_" + std::to_string(i);
  for (int i = 0; i < spec.obs_dim; ++i) h += ",obs_" + std::to_string(i);
  for (int i = 0; i < spec.nq; ++i) h += ",qpos_" + std::to_string(i);
  for (int i = 0; i < spec.nv; ++i) h += ",qvel_" + std::to_string(i);
  return h + "\n";
}

std::string CsvRow(const Env& env, const Row& r) {
  static const StepResult kNone;
  const TaskSpec& spec = env.spec();
  const StepResult& s = r.result ? *r.result : kNone;
  const bool position = r.result && HasPosition(env);
  std::string out = std::to_string(r.step) + "," + FormatDouble(s.reward);
  for (const RewardTerm& term : TermsOf(env, r.result)) out += "," + FormatDouble(term.value);
  out += std::string(",") + (s.terminated ? "1" : "0") + "," + (s.truncated ? "1" : "0") + "," +
         (position ? FormatDouble(s.x_position) : "") + "," + (position ? FormatDouble(s.x_velocity) : "");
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
    std::string line = format == "jsonl" ? JsonRow(env, row) : CsvRow(env, row);
    std::fwrite(line.data(), 1, line.size(), stdout);
  };
  if (format == "csv") std::fputs(CsvHeader(env).c_str(), stdout);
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
