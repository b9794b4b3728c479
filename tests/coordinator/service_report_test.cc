#include "coordinator/service_report.h"

#include <gtest/gtest.h>

namespace lcerl::coordinator {
namespace {

TEST(ServiceReport, EveryFieldAndWorkerInOneJsonLine) {
  ServiceReport r;
  r.mode = "LOCKSTEP";
  r.budget_steps = 3000;
  r.learner_counted_steps = 3000;
  r.learner_updates = 2000;
  r.duplicates_dropped = 4;
  r.learner_update_seconds = 5;
  r.learner_run_seconds = 10;
  r.learner_update_phase_seconds = 0;
  r.elite_transitions_expected = 900;
  r.elite_transitions_applied = 900;
  r.tasks_reissued = 2;
  r.workers_lost = 1;
  r.assignments_lost = 3;
  r.weights_received = 17;
  r.workers["h-1"].results = 5;
  r.workers["h-1"].tasks_received = 6;
  r.workers["h-1"].task_latency_p99_ms = 1.5;
  r.workers["h-2"].results = 0;
  const std::string json = ServiceReportJson(r);
  ASSERT_FALSE(json.empty());
  EXPECT_EQ(json.back(), '\n');
  EXPECT_EQ(json.find('\n'), json.size() - 1);
  for (const char* part :
       {"{\"mode\":\"LOCKSTEP\",\"budget_steps\":3000,", "\"learner_counted_steps\":3000,", "\"learner_updates\":2000,",
        "\"duplicates_dropped\":4,", "\"elite_transitions_expected\":900,", "\"elite_transitions_applied\":900,",
        "\"tasks_reissued\":2,", "\"workers_lost\":1,", "\"assignments_lost\":3,", "\"learner_busy_fraction\":0.5,",
        "\"learner_update_phase_busy_fraction\":0,", "\"weights_received\":17,",
        "\"worker_results\":{\"h-1\":5,\"h-2\":0}",
        "\"h-1\":{\"tasks_received\":6,\"task_latency_p50_ms\":0,\"task_latency_p99_ms\":1.5,"})
    EXPECT_NE(json.find(part), std::string::npos) << part << " not in " << json;
}

}  // namespace
}  // namespace lcerl::coordinator
