// PersonalBuffer: the RL actor's own most recent transitions (paper III-C: "each actor maintains a personal buffer";
// 8,000 in Table II), from which DOPM's sensitivity states are drawn. Only the states are kept, because that is all
// the sensitivity reads. A fixed-capacity ring, oldest overwritten first. Not thread-safe; const methods may run
// concurrently with each other.
#pragma once

#include <cstdint>
#include <vector>

#include "common/util/status.h"

namespace lcerl::learner {

class PersonalBufferState;  // learner/learner_state.proto

class PersonalBuffer {
 public:
  PersonalBuffer(int64_t capacity, int obs_dim);

  // The state s of a transition (s, a, r, s') the RL actor took.
  void Add(const float* obs);

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  // The state in slot `slot` (< size()); slots are reused in ring order.
  const float* obs(int64_t slot) const { return obs_.data() + slot * obs_dim_; }

  // Checkpoints; RestoreFrom takes a state of the same capacity and dimension (InvalidArgument otherwise).
  void SaveTo(PersonalBufferState* state) const;
  Status RestoreFrom(const PersonalBufferState& state);

 private:
  int64_t capacity_;
  int obs_dim_;
  std::vector<float> obs_;
  int64_t next_ = 0;
  int64_t size_ = 0;
};

}  // namespace lcerl::learner
