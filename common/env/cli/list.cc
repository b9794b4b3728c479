// lcerl-env list: every registered task with its dims, action bounds, dt and time limit.
#include <cstdio>
#include <string>

#include <spdlog/spdlog.h>

#include "common/env/cli/commands.h"
#include "common/env/registry.h"
#include "common/util/args.h"
#include "common/util/log.h"

namespace lcerl::env::cli {

namespace {

std::string JsonArray(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + FormatDouble(v[i]);
  return s + "]";
}

// Bounds are uniform in every task; print one interval when they are, the arrays otherwise.
std::string BoundsText(const TaskSpec& s) {
  bool uniform = true;
  for (size_t i = 1; i < s.action_low.size(); ++i)
    uniform = uniform && s.action_low[i] == s.action_low[0] && s.action_high[i] == s.action_high[0];
  if (uniform && !s.action_low.empty())
    return "[" + FormatDouble(s.action_low[0]) + "," + FormatDouble(s.action_high[0]) + "]";
  return JsonArray(s.action_low) + ".." + JsonArray(s.action_high);
}

}  // namespace

int List(int argc, char** argv) {
  bool json = false;
  std::string log_level = "warn";
  ArgParser parser("lcerl-env list", "Every task with obs dim, action dim, bounds, dt and max steps.");
  parser.AddBool("json", &json, "one JSON object per task per line instead of a table");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(parser, "lcerl-env list", argc, argv)) return *exit_code;
  if (Status s = InitLogging("env", log_level); !s.ok()) return UsageError("lcerl-env list", s);
  if (!json) std::printf("%-16s %7s %10s %-12s %6s %10s %9s\n", "task", "obs_dim", "action_dim", "bounds", "dt",
                         "frame_skip", "max_steps");
  for (const std::string& name : RegisteredTaskNames()) {
    StatusOr<TaskSpec> spec = DescribeTask(name);
    if (!spec.ok()) {
      spdlog::error("{}", spec.status().ToString());
      return 1;
    }
    const TaskSpec& s = *spec;
    if (json) {
      std::printf("{\"task\":\"%s\",\"obs_dim\":%d,\"action_dim\":%d,\"action_low\":%s,\"action_high\":%s,"
                  "\"dt\":%s,\"frame_skip\":%d,\"max_episode_steps\":%d}\n",
                  s.name.c_str(), s.obs_dim, s.action_dim, JsonArray(s.action_low).c_str(),
                  JsonArray(s.action_high).c_str(), FormatDouble(s.dt).c_str(), s.frame_skip, s.max_episode_steps);
    } else {
      std::printf("%-16s %7d %10d %-12s %6s %10d %9d\n", s.name.c_str(), s.obs_dim, s.action_dim,
                  BoundsText(s).c_str(), FormatDouble(s.dt).c_str(), s.frame_skip, s.max_episode_steps);
    }
  }
  return 0;
}

}  // namespace lcerl::env::cli
