#include "coordinator/elite_ledger.h"

#include <string>

namespace lcerl::coordinator {

void EliteLedger::Applied(uint64_t task, int64_t applied) {
  unapplied_.erase(task);
  applied_[task] = applied;
}

Status EliteLedger::Reconcile(int64_t* expected_total, int64_t* applied_total) {
  Status first_mismatch;
  for (auto it = applied_.begin(); it != applied_.end();) {
    const auto episode = episode_.find(it->first);
    if (episode == episode_.end()) {
      ++it;
      continue;
    }
    if (it->second != episode->second && first_mismatch.ok())
      first_mismatch = Status::Internal("learner applied " + std::to_string(it->second) + " transitions of elite task " +
                                        std::to_string(it->first) + ", its episode has " +
                                        std::to_string(episode->second));
    *expected_total += episode->second;
    *applied_total += it->second;
    episode_.erase(episode);
    it = applied_.erase(it);
  }
  return first_mismatch;
}

}  // namespace lcerl::coordinator
