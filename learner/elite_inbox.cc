#include "learner/elite_inbox.h"

#include <algorithm>

namespace lcerl::learner {

EliteInbox::EliteInbox(int obs_dim, int act_dim, size_t max_pending_tasks)
    : obs_dim_(obs_dim), act_dim_(act_dim), max_pending_tasks_(max_pending_tasks) {}

EliteInbox::Offered EliteInbox::Offer(const msg::TransitionBatch& b) {
  Offered out;
  const int64_t count = b.count();
  if (b.obs_dim() != static_cast<uint32_t>(obs_dim_) || b.act_dim() != static_cast<uint32_t>(act_dim_))
    return out.verdict = Verdict::kWrongShape, out;
  if (applied_.count(b.task_id())) {
    duplicates_ += static_cast<uint64_t>(count);
    out.duplicates = count;
    return out;
  }
  auto it = pending_.find(b.task_id());
  if (it == pending_.end()) {
    if (pending_.size() >= max_pending_tasks_) return out.verdict = Verdict::kFull, out;
    it = pending_.emplace(b.task_id(), Task{}).first;
  }
  Task& t = it->second;
  const int64_t first = b.first_step(), have = t.steps();
  if (first > have) return out.verdict = Verdict::kGap, out;
  const int64_t skip = std::min(have - first, count);
  duplicates_ += static_cast<uint64_t>(skip);
  out.duplicates = skip;
  for (int64_t i = skip; i < count; ++i) {
    t.obs.insert(t.obs.end(), b.obs().begin() + i * obs_dim_, b.obs().begin() + (i + 1) * obs_dim_);
    t.actions.insert(t.actions.end(), b.actions().begin() + i * act_dim_, b.actions().begin() + (i + 1) * act_dim_);
    t.rewards.push_back(b.rewards()[i]);
    t.next_obs.insert(t.next_obs.end(), b.next_obs().begin() + i * obs_dim_, b.next_obs().begin() + (i + 1) * obs_dim_);
    t.terminated.push_back(b.terminated()[i] ? 1 : 0);
  }
  out.taken = count - skip;
  if (out.taken > 0) {
    out.verdict = Verdict::kTaken;
    if (b.episode_end()) t.episode_end = true;
  }
  return out;
}

int64_t EliteInbox::steps(uint64_t task) const {
  auto it = pending_.find(task);
  return it == pending_.end() ? 0 : it->second.steps();
}

bool EliteInbox::episode_ended(uint64_t task) const {
  auto it = pending_.find(task);
  return it != pending_.end() && it->second.episode_end;
}

void EliteInbox::CopyStep(uint64_t task, int64_t index, Step* step) const { Copy(pending_.at(task), index, step); }

void EliteInbox::Copy(const Task& t, int64_t index, Step* step) const {
  step->obs.assign(t.obs.begin() + index * obs_dim_, t.obs.begin() + (index + 1) * obs_dim_);
  step->action.assign(t.actions.begin() + index * act_dim_, t.actions.begin() + (index + 1) * act_dim_);
  step->next_obs.assign(t.next_obs.begin() + index * obs_dim_, t.next_obs.begin() + (index + 1) * obs_dim_);
  step->reward = t.rewards[index];
  step->terminated = t.terminated[index] != 0;
}

void EliteInbox::MarkApplied(uint64_t task) {
  pending_.erase(task);
  applied_.insert(task);
}

EliteInbox::Arrival EliteInbox::TakeArrived(Step* step) {
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    Task& t = it->second;
    if (t.taken < t.steps()) {
      Copy(t, t.taken++, step);
      return {Arrival::kStep, it->first, t.taken};
    }
    if (t.episode_end) {
      const Arrival done{Arrival::kCompleted, it->first, t.taken};
      MarkApplied(it->first);
      return done;
    }
  }
  return {};
}

void EliteInbox::Restore(const std::set<uint64_t>& applied_tasks, uint64_t duplicates) {
  pending_.clear();
  applied_ = applied_tasks;
  duplicates_ = duplicates;
}

}  // namespace lcerl::learner
