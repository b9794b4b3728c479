#include "deploy/cli/eval_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/config/config.h"
#include "common/env/registry.h"
#include "common/episode/episode_runner.h"
#include "common/episode/evaluation.h"
#include "common/episode/task_options.h"
#include "common/nn/actor_file.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "common/util/text.h"
#include "deploy/cli/actor_on_task.h"
#include "deploy/cli/memg_eval_command.h"

namespace lcerl {
namespace {

constexpr const char* kProgram = "lcerl eval";

void AppendNumber(std::string& out, const char* format, double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), format, v);
  out += buf;
}

// The trajectory file of --record-states: one CSV row per env step, written as the evaluation runs so that a long
// evaluation does not hold every step in memory.
class StateRecorder {
 public:
  static StatusOr<StateRecorder> Open(const std::string& path, const env::TaskSpec& spec) {
    std::FILE* file = std::fopen(path.c_str(), "w");
    if (file == nullptr) return Status::IOError(path + ": cannot open for writing");
    std::string header = "episode,step,reward,terminated,truncated,x_position";
    for (int i = 0; i < spec.obs_dim; ++i) header += ",obs_" + std::to_string(i);
    for (int i = 0; i < spec.action_dim; ++i) header += ",action_" + std::to_string(i);
    header += "\n";
    std::fputs(header.c_str(), file);
    return StateRecorder(path, file, spec.obs_dim, spec.action_dim);
  }
  StateRecorder(StateRecorder&& other) noexcept
      : path_(std::move(other.path_)), file_(std::exchange(other.file_, nullptr)), obs_dim_(other.obs_dim_),
        action_dim_(other.action_dim_) {}
  ~StateRecorder() {
    if (file_ != nullptr) std::fclose(file_);
  }

  void Record(const episode::EvalStep& s) {
    row_.clear();
    row_ += std::to_string(s.episode) + "," + std::to_string(s.step) + ",";
    AppendNumber(row_, "%.17g", s.result->reward);
    row_ += s.result->terminated ? ",1" : ",0";
    row_ += s.result->truncated ? ",1," : ",0,";
    AppendNumber(row_, "%.17g", s.result->x_position);
    for (int i = 0; i < obs_dim_; ++i) row_ += ',', AppendNumber(row_, "%.17g", s.obs[i]);
    // Actions are float32, as the actor computed them.
    for (int i = 0; i < action_dim_; ++i) row_ += ',', AppendNumber(row_, "%.9g", s.action[i]);
    row_ += '\n';
    std::fwrite(row_.data(), 1, row_.size(), file_);
  }

  Status Close() {
    const bool failed = std::ferror(file_) != 0;
    const bool close_failed = std::fclose(std::exchange(file_, nullptr)) != 0;
    return failed || close_failed ? Status::IOError(path_ + ": write failed") : Status::OK();
  }

 private:
  StateRecorder(std::string path, std::FILE* file, int obs_dim, int action_dim)
      : path_(std::move(path)), file_(file), obs_dim_(obs_dim), action_dim_(action_dim) {}
  std::string path_;
  std::FILE* file_;
  int obs_dim_, action_dim_;
  std::string row_;  // reused: a Humanoid row is a few kB
};

std::string ResultJson(const std::string& task, int64_t episodes, int64_t seed, const episode::EvalResult& r,
                       const std::string& record_path) {
  const auto [lowest, highest] = std::minmax_element(r.returns.begin(), r.returns.end());
  std::string json = "{\"task\":\"" + task + "\",\"episodes\":" + std::to_string(episodes) +
                     ",\"seed\":" + std::to_string(seed) + ",\"return_mean\":";
  AppendNumber(json, "%.17g", r.return_mean);
  json += ",\"return_std\":";
  AppendNumber(json, "%.17g", r.return_std);
  json += ",\"return_min\":";
  AppendNumber(json, "%.17g", *lowest);
  json += ",\"return_max\":";
  AppendNumber(json, "%.17g", *highest);
  json += ",\"env_steps\":" + std::to_string(r.env_steps) + ",\"returns\":[";
  for (size_t i = 0; i < r.returns.size(); ++i) {
    if (i > 0) json += ',';
    AppendNumber(json, "%.17g", r.returns[i]);
  }
  json += "]";
  // The path as given; escaping covers what a file name may hold that JSON does not allow raw.
  if (!record_path.empty()) json += ",\"record_states\":" + JsonString(record_path);
  return json + "}";
}

}  // namespace

int RunEvalCommand(int argc, char** argv) {
  std::string actor_path, task, split, record_path, log_level = "warn";
  int64_t episodes = 10, seed = 0;
  ArgParser p(kProgram,
              "Returns of a saved actor (final_actor.pb), noise-free, as one JSON line: return_mean, return_std\n"
              "(population), return_min, return_max, returns (each episode's), env_steps. The episodes are those\n"
              "of the run's own measurements: --seed <config seed + eval.seed_offset> and --episodes\n"
              "<lcerl.final_eval_episodes> reproduce output.json's return of the output actor.");
  p.AddString("actor", &actor_path, "actor file");
  p.AddString("task", &task, "task name (lcerl-env list); default with --config: its task.name");
  p.AddInt("episodes", &episodes, "episodes");
  p.AddInt("seed", &seed, "seed of the evaluation env's resets");
  p.AddString("record-states", &record_path,
              "write every step as CSV: episode,step,reward,terminated,truncated,x_position,obs_*,action_*");
  p.AddString("split", &split, "data split for tasks that have one (e.g. test for the microgrid)");
  p.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  // The run's config gives the task options the actor was trained with (e.g. task.reset_noise_scale), and for
  // MEMG-v0's test split (docs/memg.md) also an output directory and the rule-based baseline.
  MemgEvalArgs memg;
  p.AddString("config", &memg.config_path, "the run's config.pbtxt: its task and task options");
  p.AddRepeated("set", &memg.overrides, "override one config field, a.b.c=VALUE");
  p.AddString("out", &memg.out_dir, "with --split: write the per-day CSV and cumulative-cost SVG here");
  p.AddString("baseline", &memg.baseline, "with --split, instead of --actor: rule (the rule-based dispatcher)");
  if (auto exit_code = ParseCommandLine(p, kProgram, argc, argv, 2)) return *exit_code;
  if (!split.empty() || !memg.baseline.empty()) {
    if (!record_path.empty())
      return UsageError(kProgram, Status::InvalidArgument("--record-states does not apply to --split/--baseline"));
    memg.actor_path = actor_path;
    memg.task = task;
    memg.split = split.empty() ? "test" : split;
    if (Status s = InitLogging("eval", log_level); !s.ok()) return UsageError(kProgram, s);
    return RunMemgSplitEval(memg);
  }
  if (!memg.out_dir.empty()) return UsageError(kProgram, Status::InvalidArgument("--out applies to --split only"));
  if (actor_path.empty()) return UsageError(kProgram, Status::InvalidArgument("--actor is required"));
  if (task.empty() && memg.config_path.empty())
    return UsageError(kProgram, Status::InvalidArgument("--task (or --config) is required"));
  if (episodes <= 0 || episodes > 1000000)
    return UsageError(kProgram, Status::InvalidArgument("--episodes must be in 1..1000000"));
  if (seed < 0) return UsageError(kProgram, Status::InvalidArgument("--seed must be >= 0"));
  if (Status s = InitLogging("eval", log_level); !s.ok()) return UsageError(kProgram, s);

  auto opened = OpenActorOnTask({actor_path, task, memg.config_path, memg.overrides});
  if (!opened.ok()) {
    if (IsActorFileError(opened.status())) return spdlog::error("{}", opened.status().ToString()), 1;
    return UsageError(kProgram, opened.status());
  }
  task = opened->config.task().name();
  env::Env& env = *opened->env;
  const nn::ActorSnapshot& actor = opened->actor;
  const env::TaskSpec& spec = env.spec();

  std::optional<StateRecorder> recorder;
  if (!record_path.empty()) {
    auto opened = StateRecorder::Open(record_path, spec);
    if (!opened.ok()) return spdlog::error("{}", opened.status().ToString()), 1;
    recorder.emplace(std::move(*opened));
  }
  // The same actor policy as the runners' archive and elite measurements (and TD3's own Act: one-row forward).
  episode::ActorPolicy actor_policy(actor.shape, actor.params.data(), spec);
  const episode::Policy policy = [&actor_policy](const float* obs, float* action) { actor_policy(obs, action); };
  episode::EvalObserver observe;
  if (recorder) observe = [&recorder](const episode::EvalStep& step) { recorder->Record(step); };
  const episode::EvalResult r =
      episode::EvaluatePolicy(env, policy, static_cast<uint64_t>(seed), static_cast<int>(episodes), observe);
  if (recorder) {
    if (Status s = recorder->Close(); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
  }
  std::printf("%s\n", ResultJson(task, episodes, seed, r, record_path).c_str());
  return 0;
}

}  // namespace lcerl
