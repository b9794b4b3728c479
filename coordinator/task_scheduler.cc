#include "coordinator/task_scheduler.h"

#include <algorithm>
#include <cmath>

namespace lcerl::coordinator {

TaskScheduler::TaskScheduler(const Options& options) : options_(options) {}

void TaskScheduler::Submit(uint64_t task) {
  tasks_[task] = Task{};
  queue_.push_back(task);
}

TaskScheduler::HeartbeatOutcome TaskScheduler::OnHeartbeat(const Heartbeat& beat, Clock::time_point now) {
  HeartbeatOutcome outcome;
  auto [it, joined] = workers_.try_emplace(beat.worker);
  Worker& w = it->second;
  outcome.joined = joined;
  if (joined || w.dead) w.joined = now;  // a revived worker's reader may be matching again
  w.last_seen = now;
  w.dead = false;
  // A worker's first heartbeats often come before its transition writer matched: only a loss is worth a warning
  // (the worker itself warns when it never matched, WorkerService).
  const bool reaches = beat.transition_readers > 0;
  outcome.lost_learner = !reaches && w.reaches_learner && !joined;
  outcome.found_learner = reaches && !w.reaches_learner && !joined;
  w.reaches_learner = reaches;
  const auto grace = std::chrono::duration<double>(options_.assignment_grace_seconds);
  const bool idle = beat.tasks_running == 0 && beat.tasks_done == w.last_done && w.in_flight > 0 &&
                    now - w.last_assigned > grace;
  w.idle_beats = idle ? w.idle_beats + 1 : 0;
  w.last_done = beat.tasks_done;
  if (w.idle_beats >= 2) {
    outcome.requeued = Requeue(beat.worker);
    counters_.assignments_lost += static_cast<uint64_t>(outcome.requeued);
    w.idle_beats = 0;
    if (outcome.requeued > 0) Strike(w, now);  // none: it held only tasks answered by others, and dropped them
  }
  return outcome;
}

bool TaskScheduler::OnResult(uint64_t task, const std::string& from, Clock::time_point now) {
  if (auto w = workers_.find(from); w != workers_.end() && w->second.still_running.erase(task) > 0) {
    // Its late answer to a task another worker answered first: the slot that task held is free now.
    if (w->second.in_flight > 0) --w->second.in_flight;
    return false;
  }
  auto it = tasks_.find(task);
  if (it == tasks_.end() || it->second.done) return false;
  const std::vector<std::string>& assignees = it->second.assignees;
  if (std::find(assignees.begin(), assignees.end(), from) == assignees.end()) {
    ++counters_.results_refused;
    return false;
  }
  it->second.done = true;
  if (it->second.worker.empty()) {
    // Answered while queued again (re-issued after a lease, a lost assignment or a timeout): it goes out no more.
    queue_.erase(std::remove(queue_.begin(), queue_.end(), task), queue_.end());
  } else if (auto w = workers_.find(it->second.worker); w != workers_.end() && w->second.in_flight > 0) {
    // The worker it went to last still runs it when another answered first (a re-issued task answered by its
    // earlier worker): its slot stays taken until it answers too, or is found idle, or dies.
    if (it->second.worker == from) --w->second.in_flight;
    else w->second.still_running.emplace(task, now);
  }
  if (auto w = workers_.find(from); w != workers_.end()) {
    ++w->second.results;
    w->second.strikes = 0;
    w->second.benched_until = Clock::time_point();
  }
  return true;
}

std::vector<TaskScheduler::WorkerLoss> TaskScheduler::ExpireTasks(Clock::time_point now) {
  std::vector<WorkerLoss> lost;
  if (options_.task_timeout_seconds <= 0) return lost;
  const auto timeout = std::chrono::duration<double>(options_.task_timeout_seconds);
  for (auto& [id, w] : workers_) {  // a copy another answered that this worker never got: its slot, without a strike
    for (auto it = w.still_running.begin(); it != w.still_running.end();) {
      if (now - it->second < timeout) {
        ++it;
        continue;
      }
      it = w.still_running.erase(it);
      if (w.in_flight > 0) --w.in_flight;
    }
  }
  for (auto it = tasks_.rbegin(); it != tasks_.rend(); ++it) {  // pushed to the front newest first, as in Requeue
    Task& t = it->second;
    if (t.done || t.worker.empty() || now - t.assigned < timeout) continue;
    Worker& w = workers_[t.worker];
    if (w.in_flight > 0) --w.in_flight;
    auto entry = std::find_if(lost.begin(), lost.end(), [&](const WorkerLoss& l) { return l.worker == t.worker; });
    if (entry == lost.end()) {
      Strike(w, now);  // once per worker per sweep, however many of its tasks ran out
      entry = lost.insert(lost.end(), {t.worker, 0});
    }
    ++entry->requeued;
    t.worker.clear();
    queue_.push_front(it->first);
    ++counters_.tasks_timed_out;
  }
  return lost;
}

void TaskScheduler::Strike(Worker& w, Clock::time_point now) {
  w.strikes = std::min(w.strikes + 1, 30);
  const double bench = std::min(300.0, options_.lease_seconds * std::ldexp(1.0, w.strikes - 1));
  w.benched_until = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(bench));
}

bool TaskScheduler::Benched(const std::string& worker, Clock::time_point now) const {
  auto it = workers_.find(worker);
  return it != workers_.end() && now < it->second.benched_until;
}

std::vector<TaskScheduler::WorkerLoss> TaskScheduler::ExpireLeases(Clock::time_point now) {
  std::vector<WorkerLoss> lost;
  const auto lease = std::chrono::duration<double>(options_.lease_seconds);
  for (auto& [id, w] : workers_) {
    if (w.dead || now - w.last_seen < lease) continue;
    w.dead = true;
    ++counters_.workers_lost;
    const int requeued = Requeue(id);
    counters_.tasks_reissued += static_cast<uint64_t>(requeued);
    lost.push_back({id, requeued});
  }
  return lost;
}

std::vector<TaskScheduler::Assignment> TaskScheduler::Dispatch(int reachable_workers, Clock::time_point now) {
  std::vector<Assignment> out;
  const int slots = std::max(1, options_.tasks_per_worker);
  const int alive = alive_workers();
  if (alive == 0) return out;
  if (reachable_workers < alive) {
    Clock::time_point newest;
    for (const auto& [id, w] : workers_)
      if (!w.dead) newest = std::max(newest, w.joined);
    if (now - newest < std::chrono::duration<double>(options_.reachability_wait_seconds)) return out;
  }
  while (!queue_.empty()) {
    Worker* chosen = nullptr;
    const std::string* chosen_id = nullptr;
    int least = slots;
    for (auto& [id, w] : workers_) {
      if (!w.dead && w.reaches_learner && w.in_flight < least && now >= w.benched_until)
        chosen = &w, chosen_id = &id, least = w.in_flight;
    }
    if (!chosen) break;
    const uint64_t task = queue_.front();
    queue_.pop_front();
    auto found = tasks_.find(task);
    if (found == tasks_.end() || found->second.done) continue;  // forgotten or answered while queued
    Task& t = found->second;
    t.worker = *chosen_id;
    t.assigned = now;
    if (std::find(t.assignees.begin(), t.assignees.end(), *chosen_id) == t.assignees.end())
      t.assignees.push_back(*chosen_id);
    ++chosen->in_flight;
    chosen->last_assigned = now;
    out.push_back({task, *chosen_id});
  }
  return out;
}

bool TaskScheduler::Done(uint64_t task) const {
  auto it = tasks_.find(task);
  return it != tasks_.end() && it->second.done;
}

void TaskScheduler::Forget(uint64_t task) { tasks_.erase(task); }

int TaskScheduler::alive_workers() const {
  int alive = 0;
  for (const auto& [id, w] : workers_) alive += w.dead ? 0 : 1;
  return alive;
}

std::map<std::string, uint64_t> TaskScheduler::ResultsPerWorker() const {
  std::map<std::string, uint64_t> out;
  for (const auto& [id, w] : workers_) out[id] = w.results;
  return out;
}

int TaskScheduler::Requeue(const std::string& worker) {
  int n = 0;
  for (auto it = tasks_.rbegin(); it != tasks_.rend(); ++it) {  // pushed to the front newest first: oldest ends first
    Task& t = it->second;
    if (t.done || t.worker != worker) continue;
    t.worker.clear();
    queue_.push_front(it->first);
    ++n;
  }
  workers_[worker].in_flight = 0;
  workers_[worker].still_running.clear();
  return n;
}

}  // namespace lcerl::coordinator
