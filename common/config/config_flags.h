// ConfigFlags: --config FILE, --set a.b.c=VALUE (repeatable) and --task NAME, the one way every lcerl command
// reads a run configuration (docs/cli.md). Load() reads, overrides and validates (config::LoadRunConfig).
#pragma once

#include <string>
#include <vector>

#include "common/config/config.h"
#include "common/util/args.h"

namespace lcerl::config {

struct ConfigFlags {
  std::string path;
  std::vector<std::string> overrides;
  std::string task;

  void AddTo(ArgParser& parser) {
    parser.AddString("config", &path, "run configuration, Protobuf text format (deploy/configs/*.pbtxt)");
    parser.AddRepeated("set", &overrides, "override one field after reading: a.b.c=VALUE");
    parser.AddString("task", &task, "short for --set task.name=NAME");
  }
  // extra: overrides the command itself derives from its own flags, applied last.
  StatusOr<RunConfig> Load(const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> all = overrides;
    if (!task.empty()) all.push_back("task.name=" + task);
    all.insert(all.end(), extra.begin(), extra.end());
    return LoadRunConfig(path, all);
  }
};

}  // namespace lcerl::config
