// service.json: what the DDS service did to keep a run exact and how its transport performed, beside Algorithm 1's
// own records (common/io/run_records.h). Written once, at the end of a run, by the coordinator; the tests and
// docs/service.md read it. One struct, one writer.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace lcerl::coordinator {

// One worker as its last heartbeat and the scheduler saw it.
struct WorkerDelivery {
  uint64_t results = 0;  // task results accepted from it
  uint64_t tasks_received = 0;
  double task_latency_p50_ms = 0, task_latency_p99_ms = 0, task_latency_max_ms = 0;
  uint64_t env_steps = 0;
};

struct ServiceReport {
  std::string mode;  // ServiceMode name
  int64_t budget_steps = 0;
  // The learner's FINISH report.
  int64_t learner_counted_steps = 0, learner_updates = 0, duplicates_dropped = 0;
  double learner_update_seconds = 0, learner_run_seconds = 0, learner_update_phase_seconds = 0;
  int64_t transition_batches = 0, transitions_received = 0;
  double transition_latency_p50_ms = 0, transition_latency_p99_ms = 0;
  // Exactly-once bookkeeping: the elites' episode steps within the budget, and what the learner applied of them.
  int64_t elite_transitions_expected = 0, elite_transitions_applied = 0;
  // The scheduler's repairs (task_scheduler.h).
  uint64_t tasks_reissued = 0, workers_lost = 0, assignments_lost = 0, tasks_timed_out = 0;
  // Samples under the run's id that answered nothing asked (answer_checks.h), and task results from a worker the
  // task never went to: written by some other process, refused.
  uint64_t foreign_samples_dropped = 0, results_refused = 0;
  // lcerl/weights delivery to the coordinator.
  int64_t weights_received = 0;
  double weights_latency_p50_ms = 0, weights_latency_p99_ms = 0;
  std::map<std::string, WorkerDelivery> workers;  // by worker id: every worker seen, dead ones too
};

// One JSON object and a newline. Besides the fields above, the busy fractions (update seconds over run seconds
// and over update-phase seconds; 0 when the denominator is) and worker_results (worker id -> results).
std::string ServiceReportJson(const ServiceReport& report);

}  // namespace lcerl::coordinator
