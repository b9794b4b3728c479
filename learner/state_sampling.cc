#include "learner/state_sampling.h"

#include <algorithm>
#include <numeric>

namespace lcerl::learner {
namespace {

template <typename Buffer>
std::vector<float> Gather(const Buffer& buffer, const std::vector<int64_t>& slots) {
  const int dim = buffer.obs_dim();
  std::vector<float> states(slots.size() * dim);
  for (size_t r = 0; r < slots.size(); ++r) {
    const float* obs = buffer.obs(slots[r]);
    std::copy(obs, obs + dim, states.begin() + static_cast<std::ptrdiff_t>(r * dim));
  }
  return states;
}

}  // namespace

std::vector<int64_t> SampleSlots(int64_t size, int64_t count, bool with_replacement, Rng& rng) {
  std::vector<int64_t> slots;
  if (size <= 0 || count <= 0) return slots;
  if (with_replacement) {
    slots.resize(count);
    for (int64_t& s : slots) s = static_cast<int64_t>(rng.Below(static_cast<uint64_t>(size)));
    return slots;
  }
  const int64_t rows = std::min(count, size);
  std::vector<int64_t> pool(size);
  std::iota(pool.begin(), pool.end(), int64_t{0});
  for (int64_t i = 0; i < rows; ++i) {
    const int64_t j = i + static_cast<int64_t>(rng.Below(static_cast<uint64_t>(size - i)));
    std::swap(pool[i], pool[j]);
  }
  pool.resize(rows);
  return pool;
}

std::vector<float> SampleStates(const ReplayBuffer& buffer, int64_t count, bool with_replacement, Rng& rng) {
  return Gather(buffer, SampleSlots(buffer.size(), count, with_replacement, rng));
}

std::vector<float> SampleStates(const PersonalBuffer& buffer, int64_t count, bool with_replacement, Rng& rng) {
  return Gather(buffer, SampleSlots(buffer.size(), count, with_replacement, rng));
}

}  // namespace lcerl::learner
