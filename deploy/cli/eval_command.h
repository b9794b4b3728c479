// `lcerl eval --actor FILE --task T --episodes E [--seed S] [--config RUN/config.pbtxt] [--record-states FILE]`:
// the noise-free returns of a saved actor as one JSON line on stdout (return_mean, return_std, return_min,
// return_max, returns, env_steps; numbers %.17g). It runs episode::EvaluatePolicy, the measurement every runner
// uses, so with a run's evaluation seed (config seed + eval.seed_offset) and episode count it reproduces the
// return the run recorded for that actor. --record-states writes every step of every episode as CSV
// (docs/results-format.md). With --split or --baseline it is the microgrid's test-split evaluation
// (memg_eval_command.h). Exit codes as every lcerl command: 0, 2 for bad usage, 1 at run time. Not thread-safe.
#pragma once

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "eval".
int RunEvalCommand(int argc, char** argv);

}  // namespace lcerl
