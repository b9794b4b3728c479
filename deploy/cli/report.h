// `lcerl report DIR... [--out DIR] [--baseline ARM]`: results across runs and seeds (docs/results-format.md).
// Reads each run directory's config.pbtxt and curve.csv, groups runs by (task, algorithm incl. ablation, step
// counting), or in a sweep directory by (task, arm), and writes into --out (default ./report):
//   report.md    final returns (mean +- std, RL actor's, env steps, wall time); statistics over seeds (median, IQM
//                with a 95 % stratified bootstrap CI, per-seed finals, Wilcoxon p against the baseline, collapse
//                count, area under the curve); the two-sided Wilcoxon rank-sum tests; links to the charts
//   summary.csv  one row per task and group, the statistics in full precision
//   report.html  the statistics table and every chart inline: one self-contained file
//   SVGs         one learning-curve chart per task (mean with a +-std band over seeds); per task, for the arms whose
//                runs kept metrics/*.csv, the learner's mean Q and critic loss at each evaluation (the paper's
//                Fig. 9: mean_q_<task>.svg, critic_loss_<task>.svg); and per LCERL run with a generations.jsonl a
//                fitness-per-generation chart (f_before, children by operator, archive best); for MEMG-v0 runs with
//                test-split results, the cumulative test cost per arm (Fig. 12: test_cost_<task>.svg); with
//                --kde-dims I,J a heat map of visited states per task and arm (Fig. 10: kde_<task>_<arm>.svg)
// The Markdown also goes to stdout.
// Exit codes as every lcerl command: 0, 2 for bad usage or unreadable inputs (naming the file), 1 if writing fails.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "report".
int RunReportCommand(int argc, char** argv);

struct ReportOptions {
  std::vector<std::string> dirs;   // run directories, trees of them, or sweep directories
  std::string out_dir = "report";
  std::string baseline;            // the group every other is tested against; empty: the task's first group
  int bootstrap_replicates = 10000;
  uint64_t bootstrap_seed = 0;
  double collapse_from_fraction = 0.2;
  bool print_markdown = true;      // report.md to stdout too
  // The paper's Fig. 10: with two observation indices, a density heat map of the visited states per task and arm,
  // from each run directory's states.csv (`lcerl eval ... --record-states RUN/states.csv`); -1: none.
  int kde_x = -1, kde_y = -1;
  bool fitness_charts = true;  // per-run fitness charts (a study of many runs may leave them out)
};
// The command's work, for callers that have the options already (`lcerl sweep` at its end). Same exit codes.
int RunReport(const ReportOptions& options);

}  // namespace lcerl
