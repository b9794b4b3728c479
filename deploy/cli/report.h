// `lcerl report DIR... [--out DIR]`: results across runs and seeds (docs/results-format.md). Reads each run
// directory's config.pbtxt and curve.csv, groups runs by (task, algorithm incl. ablation, step counting), and
// writes into --out (default ./report): report.md (final return mean +- std over seeds, RL actor's return,
// total env steps, wall time, seeds; the two-sided Wilcoxon rank-sum test between algorithms per task) and one
// SVG learning-curve chart per task (mean with a +-std band over seeds), and per LCERL run with a
// generations.jsonl a fitness-per-generation SVG (f_before, children by operator, archive best). The Markdown
// also goes to stdout.
// Exit codes as every lcerl command: 0, 2 for bad usage or unreadable inputs (naming the file), 1 if writing fails.
#pragma once

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "report".
int RunReportCommand(int argc, char** argv);

}  // namespace lcerl
