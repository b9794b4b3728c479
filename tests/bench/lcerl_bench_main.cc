// lcerl-bench: performance benchmarks. `lcerl-bench SUBCOMMAND --help` for each.
#include <cstdio>
#include <cstring>

#include "tests/bench/benches.h"

namespace {

struct Subcommand {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* help;
};

constexpr Subcommand kSubcommands[] = {
    {"td3", lcerl::bench::RunTd3Bench, "TD3 updates/s and GFLOP/s for given obs/act sizes"},
    {"sac", lcerl::bench::RunSacBench, "SAC updates/s and GFLOP/s for given obs/act sizes"},
    {"dds-weights", lcerl::bench::RunDdsWeightsBench, "300 KB actor broadcast to N processes: latency, rate"},
    {"dds-transitions", lcerl::bench::RunDdsTransitionsBench, "transition batches: transitions/s, latency"},
    {"dds-sub", lcerl::bench::RunDdsSubscriber, "(internal) subscriber process of the dds benches"},
};

int Usage(std::FILE* out) {
  std::fprintf(out, "usage: lcerl-bench SUBCOMMAND [flags]   (SUBCOMMAND --help for its flags)\n\nsubcommands:\n");
  for (const Subcommand& s : kSubcommands) std::fprintf(out, "  %-12s %s\n", s.name, s.help);
  return out == stdout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage(stderr);
  if (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) return Usage(stdout);
  for (const Subcommand& s : kSubcommands) {
    if (std::strcmp(argv[1], s.name) == 0) return s.run(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "lcerl-bench: unknown subcommand '%s'\n", argv[1]);
  return Usage(stderr);
}
