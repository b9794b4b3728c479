// EliteLedger: async mode's exactly-once check of elite transitions. The learner takes an elite's transitions as
// they arrive and reports, per completed task, how many it applied; the worker's result says how many steps the
// episode had. Each task is compared once both figures are in, in whichever order they come. Also the lag bound's
// state: which submitted elite tasks the learner has not yet finished applying. Plain data, no DDS; the coordinator
// service calls it under its own lock.
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "common/util/status.h"

namespace lcerl::coordinator {

class EliteLedger {
 public:
  // An ELITE task went out.
  void Submitted(uint64_t task) { unapplied_.insert(task); }
  // The learner finished applying task's transitions: `applied` of them.
  void Applied(uint64_t task, int64_t applied);
  // The worker's result for task: its episode had `steps` steps.
  void EpisodeRan(uint64_t task, int64_t steps) { episode_[task] = steps; }
  // Whether every submitted task is applied (the next generation's elites may go out).
  bool AllApplied() const { return unapplied_.empty(); }

  // Compares every task whose two figures are in and forgets it; the totals grow by both figures. Internal naming
  // the first task whose counts differ (the others are still compared and counted).
  Status Reconcile(int64_t* expected_total, int64_t* applied_total);

 private:
  std::set<uint64_t> unapplied_;
  std::map<uint64_t, int64_t> applied_, episode_;
};

}  // namespace lcerl::coordinator
