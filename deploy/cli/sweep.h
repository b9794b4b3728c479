// `lcerl sweep`: many runs of `lcerl train --runner reference`, the product of arms (named configs, or grid cells)
// and seeds, packed on this host's CPUs (one run per CPU, its one learner thread pinned there), resumable, ending
// with `lcerl report` over the sweep (docs/experiments.md).
//   DIR/sweep.pbtxt           the plan (sweep_plan.proto): every arm's effective config, the seeds; what a resume reads
//   DIR/<arm>/arm.pbtxt       the arm's config, which each of its runs is started from with --set seed=S
//   DIR/<arm>/seed<S>/        a normal run directory (docs/results-format.md)
//   DIR/logs/sweep.log        the sweep's own lines; DIR/logs/<arm>.seed<S>.log each run's console output
//   DIR/report/               the report, at the end
// A run whose directory holds a finished run of its config is skipped, one with a checkpoint continues from it
// (`lcerl train --resume`), any other starts afresh. SIGINT/SIGTERM: every running run checkpoints and stops, then
// the sweep exits 130 (a second signal kills them at once); if the sweep itself dies, its runs get SIGTERM.
// Exit codes: 0 all runs finished, 1 a run failed (named, with its log), 2 bad usage or plan, 130 interrupted.
#pragma once

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "sweep".
int RunSweepCommand(int argc, char** argv);

}  // namespace lcerl
