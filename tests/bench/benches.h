// The subcommands of lcerl-bench. Each takes the arguments after its name (argv[0] = the subcommand) and returns
// the process exit code (0 ok, 2 bad usage, 1 failure). Add a subcommand: declare it here, define it in its own
// file, and add one row to the table in lcerl_bench_main.cc.
#pragma once

namespace lcerl::bench {

int RunTd3Bench(int argc, char** argv);  // td3_bench.cc
int RunSacBench(int argc, char** argv);  // td3_bench.cc: the same measurement of SAC
int RunDdsWeightsBench(int argc, char** argv);      // dds_bench.cc
int RunDdsTransitionsBench(int argc, char** argv);  // dds_bench.cc
int RunDdsSubscriber(int argc, char** argv);        // dds_bench.cc: the subscriber child process

}  // namespace lcerl::bench
