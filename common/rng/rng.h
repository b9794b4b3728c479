// Rng: the project's only source of randomness. A stream is fully determined by (run seed, purpose, index),
// so the same task gives the same draws on any worker and any host (docs/determinism.md):
//   Rng noise = Rng::Stream(config.seed(), "exploration");
//   Rng reset = Rng::Stream(config.seed(), "env-reset", episode_index);
// The generator (xoshiro256**) and the distributions are implemented here rather than taken from <random>,
// whose distributions differ between standard libraries. An Rng is a value: copy it to fork a stream.
// Not thread-safe; give each thread its own stream.
#pragma once

#include <cstdint>
#include <string_view>

namespace lcerl {

// Everything an Rng is, for checkpoints: the generator's four words and the normal cache.
struct RngState {
  uint64_t s[4] = {0, 0, 0, 0};
  bool has_spare = false;
  double spare = 0.0;
};

class Rng {
 public:
  // A stream seeded from the three parts through SplitMix64; different purposes never share a stream.
  static Rng Stream(uint64_t run_seed, std::string_view purpose, uint64_t index = 0);
  explicit Rng(uint64_t seed);

  uint64_t NextU64();
  // Uniform on [0, 1) with 53 random bits.
  double Uniform01();
  double Uniform(double low, double high) { return low + (high - low) * Uniform01(); }
  // Uniform integer in [0, n), unbiased. n > 0.
  uint64_t Below(uint64_t n);
  // Standard normal (Marsaglia polar method; the spare value is cached).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // The stream's exact position: FromState(state()) continues with the same draws.
  RngState state() const;
  static Rng FromState(const RngState& state);

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// 64-bit FNV-1a of a string: stable across builds and hosts (used to name streams).
uint64_t StableHash(std::string_view text);

}  // namespace lcerl
