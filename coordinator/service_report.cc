#include "coordinator/service_report.h"

#include <spdlog/fmt/fmt.h>

namespace lcerl::coordinator {

std::string ServiceReportJson(const ServiceReport& r) {
  std::string json = "{\"mode\":\"" + r.mode + "\"";
  auto integer = [&json](const char* name, int64_t value) { json += fmt::format(",\"{}\":{}", name, value); };
  auto real = [&json](const char* name, double value) { json += fmt::format(",\"{}\":{:.6g}", name, value); };
  auto fraction = [](double part, double whole) { return whole > 0 ? part / whole : 0.0; };
  integer("budget_steps", r.budget_steps);
  integer("learner_counted_steps", r.learner_counted_steps);
  integer("learner_updates", r.learner_updates);
  integer("duplicates_dropped", r.duplicates_dropped);
  integer("elite_transitions_expected", r.elite_transitions_expected);
  integer("elite_transitions_applied", r.elite_transitions_applied);
  integer("tasks_reissued", static_cast<int64_t>(r.tasks_reissued));
  integer("workers_lost", static_cast<int64_t>(r.workers_lost));
  integer("assignments_lost", static_cast<int64_t>(r.assignments_lost));
  integer("tasks_timed_out", static_cast<int64_t>(r.tasks_timed_out));
  integer("foreign_samples_dropped", static_cast<int64_t>(r.foreign_samples_dropped));
  integer("results_refused", static_cast<int64_t>(r.results_refused));
  real("learner_update_seconds", r.learner_update_seconds);
  real("learner_run_seconds", r.learner_run_seconds);
  real("learner_busy_fraction", fraction(r.learner_update_seconds, r.learner_run_seconds));
  real("learner_update_phase_seconds", r.learner_update_phase_seconds);
  real("learner_update_phase_busy_fraction", fraction(r.learner_update_seconds, r.learner_update_phase_seconds));
  integer("transition_batches", r.transition_batches);
  integer("transitions_received", r.transitions_received);
  real("transition_latency_p50_ms", r.transition_latency_p50_ms);
  real("transition_latency_p99_ms", r.transition_latency_p99_ms);
  integer("weights_received", r.weights_received);
  real("weights_latency_p50_ms", r.weights_latency_p50_ms);
  real("weights_latency_p99_ms", r.weights_latency_p99_ms);
  json += ",\"worker_results\":{";
  const char* comma = "";
  for (const auto& [id, w] : r.workers) json += fmt::format("{}\"{}\":{}", comma, id, w.results), comma = ",";
  json += "},\"workers\":{";
  comma = "";
  for (const auto& [id, w] : r.workers) {
    json += fmt::format("{}\"{}\":{{\"tasks_received\":{},\"task_latency_p50_ms\":{:.6g},\"task_latency_p99_ms\":{:.6g},"
                        "\"task_latency_max_ms\":{:.6g},\"env_steps\":{}}}",
                        comma, id, w.tasks_received, w.task_latency_p50_ms, w.task_latency_p99_ms,
                        w.task_latency_max_ms, w.env_steps);
    comma = ",";
  }
  json += "}}\n";
  return json;
}

}  // namespace lcerl::coordinator
