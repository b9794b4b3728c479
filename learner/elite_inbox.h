// EliteInbox: the learner's exactly-once intake of ELITE tasks' transitions.
//
// Workers send an elite's episode as TransitionBatches (first_step, count, episode_end). Batches of a task are
// reassembled in step order; a task re-issued after its worker died repeats steps from 0, and only the steps not
// held yet are taken (the rest count as duplicates). A batch that starts past the steps held (a gap: an earlier
// batch is missing) is refused, as is a batch of the wrong dimensions or of a new task when max_pending_tasks are
// already held. Once the learner applied a task (MarkApplied) its transitions are dropped and every later copy is a
// duplicate. Steps are copied out, so a batch arriving meanwhile never invalidates what the caller holds.
//
// Plain data: no DDS, no locking. The learner calls it under its mutex (batches come on a DDS thread).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "idl/lcerl.h"

namespace lcerl::learner {

class EliteInbox {
 public:
  enum class Verdict {
    kTaken,        // some steps taken (the rest of the batch, if any, duplicates)
    kDuplicate,    // every step already held or applied
    kWrongShape,   // obs_dim / act_dim differ from the env's
    kGap,          // first_step past the steps held
    kFull,         // a new task while max_pending_tasks are held
  };
  struct Offered {
    Verdict verdict = Verdict::kDuplicate;
    int64_t taken = 0, duplicates = 0;
  };
  // One transition, copied out of the inbox.
  struct Step {
    std::vector<float> obs, action, next_obs;
    float reward = 0;
    bool terminated = false;
  };
  // What TakeArrived found: a step of `task` (copied into the caller's Step), a task whose every step was taken
  // and whose episode ended (now applied; `steps` of it were taken), or nothing to take.
  struct Arrival {
    enum Kind { kNothing, kStep, kCompleted } kind = kNothing;
    uint64_t task = 0;
    int64_t steps = 0;
  };

  EliteInbox(int obs_dim, int act_dim, size_t max_pending_tasks);

  Offered Offer(const msg::TransitionBatch& batch);

  // Steps of task held so far (0 for an unknown or applied task), and whether the episode's last one is among them.
  int64_t steps(uint64_t task) const;
  bool episode_ended(uint64_t task) const;
  // Copies step `index` (< steps(task)) of a held task into *step.
  void CopyStep(uint64_t task, int64_t index, Step* step) const;
  // The learner applied the task: its transitions are dropped; later copies are duplicates.
  void MarkApplied(uint64_t task);
  bool applied(uint64_t task) const { return applied_.count(task) > 0; }

  // Async intake, lowest task id first: the next step not taken yet of any held task, or a task completed.
  Arrival TakeArrived(Step* step);

  uint64_t duplicates() const { return duplicates_; }
  size_t pending_tasks() const { return pending_.size(); }
  // Checkpoints: the applied tasks and the duplicate count survive; held, unapplied steps do not (the coordinator
  // resumes between two RL episodes, with no elite in flight).
  const std::set<uint64_t>& applied_tasks() const { return applied_; }
  void Restore(const std::set<uint64_t>& applied_tasks, uint64_t duplicates);

 private:
  struct Task {
    std::vector<float> obs, actions, rewards, next_obs;
    std::vector<uint8_t> terminated;
    bool episode_end = false;
    int64_t taken = 0;  // TakeArrived's cursor
    int64_t steps() const { return static_cast<int64_t>(rewards.size()); }
  };
  void Copy(const Task& t, int64_t index, Step* step) const;

  const int obs_dim_, act_dim_;
  const size_t max_pending_tasks_;
  std::map<uint64_t, Task> pending_;
  std::set<uint64_t> applied_;
  uint64_t duplicates_ = 0;
};

}  // namespace lcerl::learner
