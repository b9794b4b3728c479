#include "deploy/cli/memg_eval_command.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config/config.h"
#include "common/env/memg/memg_baseline.h"
#include "common/env/memg/memg_eval.h"
#include "common/episode/task_options.h"
#include "common/nn/actor_file.h"
#include "common/nn/mlp.h"
#include "common/util/args.h"

namespace lcerl {

int RunMemgSplitEval(const MemgEvalArgs& a) {
  using namespace env::memg;
  const char* cmd = "lcerl eval";
  if (!a.task.empty() && a.task != kMemgTaskName)
    return UsageError(cmd, Status::InvalidArgument("--split/--baseline: only MEMG-v0 has splits, task is " + a.task));
  if (a.split != "test")
    return UsageError(cmd,
                      Status::InvalidArgument("--split must be test (MEMG-v0's held-out days), got '" + a.split + "'"));
  if (a.actor_path.empty() == a.baseline.empty())
    return UsageError(cmd, Status::InvalidArgument("give exactly one of --actor FILE and --baseline rule"));
  if (!a.baseline.empty() && a.baseline != "rule")
    return UsageError(cmd, Status::InvalidArgument("--baseline must be rule, got '" + a.baseline + "'"));

  std::vector<std::string> overrides = a.overrides;
  overrides.push_back(std::string("task.name=") + kMemgTaskName);
  StatusOr<config::RunConfig> config = config::LoadRunConfig(a.config_path, overrides);
  if (!config.ok()) return UsageError(cmd, config.status());
  const env::TaskOptions options = episode::TaskOptionsFromConfig(config->task());
  StatusOr<std::unique_ptr<MemgEnv>> env = MemgEnv::Make(options.memg.value_or(kDefaultMemgParams));
  if (!env.ok()) return UsageError(cmd, env.status());
  MemgEnv& e = **env;

  const SplitTotals rule = EvaluateTestSplit(e, RuleBasedPolicy(e));
  SplitTotals totals = rule;
  std::string label = "rule-based dispatcher";
  if (!a.actor_path.empty()) {
    auto actor = nn::LoadActor(a.actor_path);
    if (!actor.ok()) return spdlog::error("{}", actor.status().ToString()), 1;
    if (actor->shape.input_dim() != kObsDim || actor->shape.output_dim() != kActionDim)
      return UsageError(
          cmd, Status::InvalidArgument(a.actor_path + ": actor is " + std::to_string(actor->shape.input_dim()) +
                                       " -> " + std::to_string(actor->shape.output_dim()) + ", MEMG-v0 needs " +
                                       std::to_string(kObsDim) + " -> " + std::to_string(kActionDim)));
    nn::Mlp<float> mlp(actor->shape, 1);
    totals = EvaluateTestSplit(e, [&](const float* obs, float* action) {
      const float* out = mlp.Forward(actor->params.data(), obs, 1, kObsDim);
      std::copy(out, out + kActionDim, action);
    });
    label = a.actor_path;
  }
  std::string json = SplitTotalsJson(totals, label, e.data().source);
  if (!a.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.out_dir, ec);
    if (ec) return spdlog::error("{}: cannot create: {}", a.out_dir, ec.message()), 1;
    const std::string csv = a.out_dir + "/memg_test_days.csv", svg = a.out_dir + "/memg_test_cost.svg";
    if (Status s = WriteDayCsv(totals, csv); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
    std::vector<std::pair<std::string, const SplitTotals*>> series = {
        {a.actor_path.empty() ? "rule-based" : "actor", &totals}};
    if (!a.actor_path.empty()) series.push_back({"rule-based", &rule});
    if (Status s = WriteCumulativeCostSvg(series, svg); !s.ok()) return spdlog::error("{}", s.ToString()), 1;
    json.pop_back();  // the closing brace: add where the files are
    json += ",\"per_day_csv\":\"" + csv + "\",\"cumulative_cost_svg\":\"" + svg + "\"}";
    std::ofstream(a.out_dir + "/memg_test.json") << json << "\n";
  }
  std::printf("%s\n", json.c_str());
  return 0;
}

}  // namespace lcerl
