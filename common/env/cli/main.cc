// lcerl-env: inspect, replay and benchmark the environments. See docs/envs.md.
#include <cstdio>
#include <cstring>
#include <string>

#include "common/env/cli/commands.h"

namespace {

const char kUsage[] =
    "usage: lcerl-env <command> [flags]\n"
    "commands:\n"
    "  list         every task with its dims, bounds, dt and time limit\n"
    "  rollout      one seeded episode (or N steps across resets) as JSON lines or CSV\n"
    "  bench        env steps/s on one core beside the raw mj_step limit\n"
    "  check-model  compare a task's shipped model with a reference MJCF file\n"
    "Run 'lcerl-env <command> --help' for its flags.\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  // Subcommands parse argv[1..]: argv[1] plays the program name.
  if (command == "list") return lcerl::env::cli::List(argc - 1, argv + 1);
  if (command == "rollout") return lcerl::env::cli::Rollout(argc - 1, argv + 1);
  if (command == "bench") return lcerl::env::cli::Bench(argc - 1, argv + 1);
  if (command == "check-model") return lcerl::env::cli::CheckModel(argc - 1, argv + 1);
  std::fprintf(stderr, "lcerl-env: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}
