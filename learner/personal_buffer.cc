#include "learner/personal_buffer.h"

#include <string>

#include "learner/learner_state.pb.h"

#include <algorithm>

namespace lcerl::learner {

PersonalBuffer::PersonalBuffer(int64_t capacity, int obs_dim)
    : capacity_(std::max<int64_t>(capacity, 1)), obs_dim_(obs_dim), obs_(capacity_ * obs_dim) {}

void PersonalBuffer::Add(const float* obs) {
  std::copy(obs, obs + obs_dim_, obs_.begin() + next_ * obs_dim_);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

void PersonalBuffer::SaveTo(PersonalBufferState* state) const {
  state->set_capacity(capacity_);
  state->set_obs_dim(obs_dim_);
  state->set_size(size_);
  state->set_next_slot(next_);
  state->mutable_obs()->Assign(obs_.begin(), obs_.begin() + size_ * obs_dim_);
}

Status PersonalBuffer::RestoreFrom(const PersonalBufferState& state) {
  if (state.capacity() != capacity_ || state.obs_dim() != obs_dim_)
    return Status::InvalidArgument("personal buffer of capacity " + std::to_string(state.capacity()) + " x " +
                                   std::to_string(state.obs_dim()) + ", this run's is " + std::to_string(capacity_) +
                                   " x " + std::to_string(obs_dim_));
  if (state.size() < 0 || state.size() > capacity_ || state.next_slot() < 0 || state.next_slot() >= capacity_ ||
      state.obs_size() != state.size() * obs_dim_)
    return Status::Corruption("personal buffer of size " + std::to_string(state.size()) + " holds " +
                              std::to_string(state.obs_size()) + " values");
  std::copy(state.obs().begin(), state.obs().end(), obs_.begin());
  size_ = state.size();
  next_ = state.next_slot();
  return Status::OK();
}

}  // namespace lcerl::learner
