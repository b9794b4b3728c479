// `lcerl eval --split test` for the microgrid MEMG-v0 (docs/memg.md, docs/cli.md): a saved actor, or the rule-based
// dispatcher (--baseline rule), over the test days in order with storage carried over; prints one JSON line
// (cost k$, carbon t, unmet energy) and, with --out DIR, writes memg_test.json, memg_test_days.csv,
// memg_test_cost.svg (cumulative cost, with the rule-based dispatcher drawn for scale), and the first test day's
// memg_dispatch.svg (electric supply stacked by source against the load) and memg_soc.svg (both stores' SOC).
// Not thread-safe (main()).
#pragma once

#include <string>
#include <vector>

namespace lcerl {

struct MemgEvalArgs {
  std::string actor_path;   // final_actor.pb; empty with baseline set
  std::string baseline;     // "rule" or empty
  std::string config_path;  // the run's config.pbtxt (task.memg options the actor was trained with); may be empty
  std::vector<std::string> overrides;  // --set a.b.c=VALUE
  std::string task;                    // must be MEMG-v0 if given
  std::string split;                   // "test" (the only split)
  std::string out_dir;                 // empty: JSON on stdout only
};

// Exit code: 0 ok, 2 bad usage or config, 1 failure at run time (as every lcerl command).
int RunMemgSplitEval(const MemgEvalArgs& args);

}  // namespace lcerl
