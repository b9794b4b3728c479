// Reading, overriding, validating and printing a run configuration (lcerl_config.proto).
// All functions are pure apart from file reading; errors name the file, the field and what is wrong, e.g.
//   "runs/a.pbtxt: lcerl.clusters: must be <= lcerl.population_size (10), got 12".
// Thread-compatible: no shared state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"

namespace lcerl::config {

// Parses Protobuf text format. source names the text in errors (a path, "--set", ...). Unknown fields are errors.
Status ParseRunConfigText(const std::string& text, const std::string& source, RunConfig* config);

// Applies "a.b.c=VALUE" to the config (scalars and enums; enum values by name, bools true|false).
Status ApplyOverride(const std::string& assignment, RunConfig* config);

// Upper limits of the semantic checks: far past any run this learner can do, so that a typo (an extra digit) is an
// invalid config and not an allocation failure or an overflow hours later.
inline constexpr int kMaxHiddenWidth = 16384;
inline constexpr int kMaxHiddenLayers = 64;
inline constexpr int kMaxBatchSize = 1 << 20;
inline constexpr int kMaxPopulation = 100000;
inline constexpr int kMaxEpisodesPerEvaluation = 1000000;
// A generation holds a parameter copy per population episode: far above their code's 5.
inline constexpr int kMaxErlEpisodesPerActor = 100;
inline constexpr int64_t kMaxBudgetSteps = int64_t{1} << 50;

// Semantic checks (every floating-point field finite; ranges, K <= N, known task, ...). source is the file name
// used in the message.
Status ValidateRunConfig(const RunConfig& config, const std::string& source);

// Reads path (empty: all defaults), applies overrides in order, validates. The full pipeline of --config/--set.
StatusOr<RunConfig> LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides);

// Sets every unset field that has an explicit default in the schema, recursively, so that printing shows the
// effective values. Fields without a schema default (task options meaning "the task's own default") stay unset.
void FillDefaults(RunConfig* config);

// The unapplied elite tasks the learner service holds (learner/elite_inbox.h); service.elite_window is at most
// half of it, since two windows are out at a time.
inline constexpr int kLearnerEliteInbox = 256;

// ERL's elites: max(1, int(elite_fraction x population_size)), as their code computes them.
int ErlElites(const ErlConfig& erl);
// Whether the algorithm runs a population over the driver ports (coordinator/driver_ports.h): LCERL, ERL and
// CEM-RL; the others run in the embedded trainer (learner/embedded_trainer.h).
bool IsPopulationAlgorithm(Algorithm algorithm);
// Whether the distributed service runs it: LCERL and ERL (CEM-RL runs in the reference runner for now).
bool ServiceRuns(Algorithm algorithm);
// The exploration noise of a population algorithm's elite episodes, one rule for the reference runner and the
// workers: lcerl.elite_exploration_noise for LCERL; 0 for ERL, whose code evaluates its population noise-free.
double EliteExplorationNoise(const RunConfig& config);

// The run id every sample of this run carries: run_id if set, else "run-<hash>" of the fields that define the
// run (seed, algorithm, task, td3, lcerl, budget, eval), so processes started separately from the same config
// file agree on it while process-local settings (dds, service, output_dir) may differ.
std::string EffectiveRunId(const RunConfig& config);
// The effective text of just those defining fields: what a checkpoint is bound to (a resume with another seed,
// task or budget is refused, one with other workers or another domain is not).
std::string DefiningConfigText(const RunConfig& config);
// DefiningConfigText of a config written as text by an earlier build (a checkpoint's header), read with today's
// schema: fields added since then take their defaults, so a checkpoint stays resumable across a schema that only
// grew. Text that does not parse comes back unchanged (and then matches nothing).
std::string NormalizeDefiningConfigText(const std::string& text);

// Text format of the config with every default filled in (what `lcerl config print` shows, config.pbtxt of a run).
std::string EffectiveConfigText(const RunConfig& config);

}  // namespace lcerl::config
