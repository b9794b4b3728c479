#include "learner/replay_buffer.h"

#include <algorithm>
#include <cstring>

namespace lcerl::learner {
namespace {

// new float[n] without value-initialisation: pages are touched only when written.
std::unique_ptr<float[]> Uninitialised(int64_t n) { return std::unique_ptr<float[]>(new float[n]); }

}  // namespace

ReplayBuffer::ReplayBuffer(int64_t capacity, int obs_dim, int act_dim)
    : capacity_(capacity),
      obs_dim_(obs_dim),
      act_dim_(act_dim),
      obs_(Uninitialised(capacity * obs_dim)),
      act_(Uninitialised(capacity * act_dim)),
      reward_(Uninitialised(capacity)),
      next_obs_(Uninitialised(capacity * obs_dim)),
      terminated_(Uninitialised(capacity)) {}

void ReplayBuffer::Add(const float* obs, const float* act, float reward, const float* next_obs, bool terminated) {
  const float done = terminated ? 1.0f : 0.0f;
  AddBatch(1, obs, act, &reward, next_obs, &done);
}

void ReplayBuffer::AddBatch(int64_t count, const float* obs, const float* act, const float* reward,
                            const float* next_obs, const float* terminated) {
  for (int64_t i = 0; i < count; ++i) {
    const int64_t slot = next_;
    std::memcpy(obs_.get() + slot * obs_dim_, obs + i * obs_dim_, sizeof(float) * obs_dim_);
    std::memcpy(act_.get() + slot * act_dim_, act + i * act_dim_, sizeof(float) * act_dim_);
    reward_[slot] = reward[i];
    std::memcpy(next_obs_.get() + slot * obs_dim_, next_obs + i * obs_dim_, sizeof(float) * obs_dim_);
    terminated_[slot] = terminated[i] != 0.0f ? 1.0f : 0.0f;
    next_ = next_ + 1 == capacity_ ? 0 : next_ + 1;
  }
  size_ = std::min(capacity_, size_ + count);
}

void ReplayBuffer::SampleInto(Rng& rng, int rows, const BatchDestination& d) const {
  for (int r = 0; r < rows; ++r) {
    const int64_t slot = static_cast<int64_t>(rng.Below(static_cast<uint64_t>(size_)));
    if (d.obs) std::memcpy(d.obs + static_cast<int64_t>(r) * d.obs_stride, obs(slot), sizeof(float) * obs_dim_);
    if (d.act) std::memcpy(d.act + static_cast<int64_t>(r) * d.act_stride, act(slot), sizeof(float) * act_dim_);
    if (d.reward) d.reward[r] = reward_[slot];
    if (d.next_obs) {
      std::memcpy(d.next_obs + static_cast<int64_t>(r) * d.next_obs_stride, next_obs(slot), sizeof(float) * obs_dim_);
    }
    if (d.terminated) d.terminated[r] = terminated_[slot];
  }
}

}  // namespace lcerl::learner
