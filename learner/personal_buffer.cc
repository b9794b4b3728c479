#include "learner/personal_buffer.h"

#include <algorithm>

namespace lcerl::learner {

PersonalBuffer::PersonalBuffer(int64_t capacity, int obs_dim)
    : capacity_(std::max<int64_t>(capacity, 1)), obs_dim_(obs_dim), obs_(capacity_ * obs_dim) {}

void PersonalBuffer::Add(const float* obs) {
  std::copy(obs, obs + obs_dim_, obs_.begin() + next_ * obs_dim_);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

}  // namespace lcerl::learner
