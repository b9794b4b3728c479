// lcerl-reference: the sequential reference run on its own, until `lcerl train --runner reference` calls it.
// Usage: lcerl-reference --config FILE [--set a.b=V ...] --out DIR
#include <cstdio>

#include "common/config/config.h"
#include "common/nn/malloc_tuning.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "deploy/reference/reference_runner.h"

int main(int argc, char** argv) {
  lcerl::nn::TuneMallocForTraining();
  std::string config_path, out, log_level = "info";
  std::vector<std::string> overrides;
  lcerl::ArgParser parser("lcerl-reference", "Run Algorithm 1 (LCERL) sequentially in one process (docs/lcerl.md).");
  parser.AddString("config", &config_path, "run config, Protobuf text format (deploy/configs/*.pbtxt)");
  parser.AddRepeated("set", &overrides, "override one field, a.b.c=VALUE (repeatable)");
  parser.AddString("out", &out, "output directory (default: the config's output_dir)");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (lcerl::Status s = parser.Parse(argc, argv); !s.ok()) return lcerl::UsageError("lcerl-reference", s);
  if (parser.help_requested()) {
    std::fputs(parser.Help().c_str(), stdout);
    return 0;
  }
  if (lcerl::Status s = lcerl::InitLogging("reference", log_level); !s.ok()) {
    return lcerl::UsageError("lcerl-reference", s);
  }
  auto config = lcerl::config::LoadRunConfig(config_path, overrides);
  if (!config.ok()) {
    std::fprintf(stderr, "lcerl-reference: %s\n", config.status().ToString().c_str());
    return 2;
  }
  if (out.empty()) out = config->output_dir();
  const lcerl::Status status = lcerl::reference::RunReference(*config, out);
  if (!status.ok()) {
    std::fprintf(stderr, "lcerl-reference: %s\n", status.ToString().c_str());
    return status.code() == lcerl::Status::Code::kInvalidArgument ? 2 : 1;
  }
  return 0;
}
