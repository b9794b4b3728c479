// The subcommands of lcerl-env (docs/envs.md, shared contract in cli.md). Each returns the process exit code:
// 0 ok, 2 bad usage (message names the problem), 1 failure at run time. Results go to stdout, logs to stderr.
#pragma once

#include <string>

namespace lcerl::env::cli {

int List(int argc, char** argv);
int Rollout(int argc, char** argv);
int Bench(int argc, char** argv);
int CheckModel(int argc, char** argv);

// Shortest text that reads back to exactly the same double ("%.17g"-exact, but without trailing noise digits).
// Non-finite values are written as NaN / Infinity / -Infinity (JSON readers such as Python's accept them).
std::string FormatDouble(double v);

}  // namespace lcerl::env::cli
