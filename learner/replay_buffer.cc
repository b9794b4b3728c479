#include "learner/replay_buffer.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "common/util/finite.h"
#include "common/util/text.h"
#include "learner/learner_state.pb.h"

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

void ReplayBuffer::SaveTo(ReplayState* state, std::vector<io::CheckpointBlob>* blobs) const {
  state->set_capacity(capacity_);
  state->set_obs_dim(obs_dim_);
  state->set_act_dim(act_dim_);
  state->set_size(size_);
  state->set_next_slot(next_);
  auto blob = [&](const char* name, const float* data, int64_t floats) {
    blobs->push_back({name, std::string_view(reinterpret_cast<const char*>(data), floats * sizeof(float))});
  };
  blob("replay.obs", obs_.get(), size_ * obs_dim_);
  blob("replay.act", act_.get(), size_ * act_dim_);
  blob("replay.reward", reward_.get(), size_);
  blob("replay.next_obs", next_obs_.get(), size_ * obs_dim_);
  blob("replay.terminated", terminated_.get(), size_);
}

Status ReplayBuffer::RestoreFrom(const ReplayState& state, const io::CheckpointContents& contents) {
  if (state.capacity() != capacity_ || state.obs_dim() != obs_dim_ || state.act_dim() != act_dim_)
    return Status::InvalidArgument("replay buffer of capacity " + std::to_string(state.capacity()) + " (" +
                                   std::to_string(state.obs_dim()) + "+" + std::to_string(state.act_dim()) +
                                   "), this run's is " + std::to_string(capacity_) + " (" + std::to_string(obs_dim_) +
                                   "+" + std::to_string(act_dim_) + ")");
  if (state.size() < 0 || state.size() > capacity_ || state.next_slot() < 0 || state.next_slot() >= capacity_)
    return Status::Corruption("replay buffer size " + std::to_string(state.size()) + ", next slot " +
                              std::to_string(state.next_slot()) + " for capacity " + std::to_string(capacity_));
  auto restore = [&](const char* name, float* data, int64_t floats) -> Status {
    for (int i = 0; i < contents.header.blob_names_size(); ++i) {
      if (contents.header.blob_names(i) != name) continue;
      const std::string& bytes = contents.blobs[i];
      if (bytes.size() != static_cast<size_t>(floats) * sizeof(float))
        return Status::Corruption(std::string(name) + ": " + std::to_string(bytes.size()) + " bytes, expected " +
                                  std::to_string(floats * sizeof(float)));
      std::memcpy(data, bytes.data(), bytes.size());
      return Status::OK();
    }
    return Status::Corruption(std::string("no array ") + name + " in the checkpoint");
  };
  const int64_t n = state.size();
  for (Status s : {restore("replay.obs", obs_.get(), n * obs_dim_), restore("replay.act", act_.get(), n * act_dim_),
                   restore("replay.reward", reward_.get(), n), restore("replay.next_obs", next_obs_.get(), n * obs_dim_),
                   restore("replay.terminated", terminated_.get(), n)})
    if (!s.ok()) return s;
  // The CRC vouches for the bytes, not for the numbers: a transition that is not finite would poison every update.
  const std::pair<const char*, std::pair<const float*, int64_t>> arrays[] = {
      {"replay.obs", {obs_.get(), n * obs_dim_}}, {"replay.act", {act_.get(), n * act_dim_}},
      {"replay.reward", {reward_.get(), n}}, {"replay.next_obs", {next_obs_.get(), n * obs_dim_}}};
  for (const auto& [name, array] : arrays)
    if (int64_t i = FirstNonFinite(array.first, array.second); i >= 0)
      return Status::Corruption(std::string(name) + "[" + std::to_string(i) + "] is " + NumberText(array.first[i]));
  for (int64_t i = 0; i < n; ++i)
    if (terminated_[i] != 0.0f && terminated_[i] != 1.0f)
      return Status::Corruption("replay.terminated[" + std::to_string(i) + "] is " + NumberText(terminated_[i]) +
                                ", not 0 or 1");
  size_ = n;
  next_ = state.next_slot();
  return Status::OK();
}

}  // namespace lcerl::learner
