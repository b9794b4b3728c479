// ReplayBuffer: a fixed-capacity ring of transitions (s, a, r, s', terminated) in float32, the oldest overwritten
// first, sampled uniformly with replacement from the caller's seeded Rng. Storage for `capacity` transitions is
// reserved up front but untouched pages cost nothing, so resident memory grows with size() up to the capacity.
// `terminated` is 1 only for a true termination: a truncated (time-limit) transition is stored with 0, so TD3
// bootstraps through it. Not thread-safe; const methods may run concurrently with each other.
#pragma once

#include <cstdint>
#include <memory>

#include <string>
#include <vector>

#include "common/io/checkpoint_file.h"
#include "common/rng/rng.h"
#include "common/util/status.h"

namespace lcerl::learner {

class ReplayState;  // learner/learner_state.proto

// Where SampleInto writes row r of a batch: obs + r * obs_stride etc.; a null pointer skips that field.
struct BatchDestination {
  float* obs = nullptr;
  int obs_stride = 0;
  float* act = nullptr;
  int act_stride = 0;
  float* reward = nullptr;  // contiguous, one per row
  float* next_obs = nullptr;
  int next_obs_stride = 0;
  float* terminated = nullptr;  // contiguous, 1 or 0
};

// The layout the learners sample a batch into (td3.h, sac.h): row r's [obs | act] at input + r * (obs_dim +
// act_dim), its next_obs in the obs columns of next_input's row r (same stride: the learner writes the next
// actions beside them), reward and terminated contiguous.
inline BatchDestination CriticInputLayout(float* input, float* next_input, int obs_dim, int act_dim, float* reward,
                                          float* terminated) {
  const int stride = obs_dim + act_dim;
  return {input, stride, input + obs_dim, stride, reward, next_input, stride, terminated};
}

class ReplayBuffer {
 public:
  ReplayBuffer(int64_t capacity, int obs_dim, int act_dim);

  void Add(const float* obs, const float* act, float reward, const float* next_obs, bool terminated);
  // Appends count transitions given as row-major flat arrays (count x obs_dim, count x act_dim, count, ...);
  // terminated holds 1 or 0 per transition.
  void AddBatch(int64_t count, const float* obs, const float* act, const float* reward, const float* next_obs,
                const float* terminated);

  // Draws rows indices uniformly from [0, size()) with replacement (rng.Below, in row order) and gathers the
  // transitions straight into the destination. Requires size() > 0.
  void SampleInto(Rng& rng, int rows, const BatchDestination& destination) const;

  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  // The transition in storage slot `slot` (< size()); slots are reused in ring order.
  const float* obs(int64_t slot) const { return obs_.get() + slot * obs_dim_; }
  const float* act(int64_t slot) const { return act_.get() + slot * act_dim_; }
  float reward(int64_t slot) const { return reward_[slot]; }
  const float* next_obs(int64_t slot) const { return next_obs_.get() + slot * obs_dim_; }
  bool terminated(int64_t slot) const { return terminated_[slot] != 0.0f; }
  // The slot the next Add writes.
  int64_t next_slot() const { return next_; }

  // Checkpoints: the ring's position in *state and its filled slots as blobs that point into this buffer (valid
  // until the next Add). RestoreFrom takes a buffer of the same capacity and dimensions, and the blobs by name
  // (io::ReadCheckpointFile's); InvalidArgument or Corruption naming what does not fit.
  void SaveTo(ReplayState* state, std::vector<io::CheckpointBlob>* blobs) const;
  Status RestoreFrom(const ReplayState& state, const io::CheckpointContents& contents);

 private:
  int64_t capacity_;
  int obs_dim_, act_dim_;
  std::unique_ptr<float[]> obs_, act_, reward_, next_obs_, terminated_;
  int64_t next_ = 0;
  int64_t size_ = 0;
};

}  // namespace lcerl::learner
