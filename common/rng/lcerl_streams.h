// The names and indices of Algorithm 1's random streams (Rng::Stream(seed, name, index)), and the id formulas that
// index them, in one place: the reference runner, the coordinator, the learner and the workers must draw the same
// numbers for the same generation on any host (docs/determinism.md). Changing a name or a formula changes every
// run's bits. Header-only constants and pure functions; thread-safe.
#pragma once

#include <cstdint>

namespace lcerl::streams {

// Indexed by child id: the sensitivity states from the personal buffer P, the SGD child's minibatches, the
// DOPM/proximal draws (rollout_worker/dopm.h).
inline constexpr char kSensitivityStates[] = "sensitivity-states";
inline constexpr char kDopm[] = "dopm";
inline constexpr char kSgdMutation[] = "sgd-mutation";
// Indexed by generation: the clustering states from D, the fitness resets (common random numbers within g).
inline constexpr char kClusterStates[] = "cluster-states";
inline constexpr char kFitnessReset[] = "fitness-reset";
// Indexed by elite task: an elite episode's reset and (lcerl.elite_exploration_noise) its action noise.
inline constexpr char kEliteReset[] = "elite-reset";
inline constexpr char kEliteNoise[] = "elite-noise";

// ERL and PDERL (coordinator/erl_driver.h): the initial individual i ("erl-population", i); generation g's plan
// ("erl-epoch", g); its k-th crossover and the mutation of slot s (ChildId(g, N, k), ChildId(g, N, s)); the e-th
// evaluation episode of g, individual-major (its reset: kEliteReset at ChildId(g, N x episodes per actor, e)).
inline constexpr char kErlPopulation[] = "erl-population";
inline constexpr char kErlEpoch[] = "erl-epoch";
inline constexpr char kErlCrossover[] = "erl-crossover";
inline constexpr char kErlMutation[] = "erl-mutation";

// CEM-RL (coordinator/cemrl_driver.h): generation g's samples ("cemrl-ask", g); individual i's episode (its reset:
// kEliteReset at ChildId(g, N, i)) and its actor steps' batches ("cemrl-actor", ChildId(g, N, i)).
inline constexpr char kCemRlAsk[] = "cemrl-ask";
inline constexpr char kCemRlActor[] = "cemrl-actor";

// Child i of generation g of a population of n: its actor id, unique and increasing over the run, which is also
// its archive id and the index of its per-child streams.
inline uint64_t ChildId(uint64_t generation, int n, int i) {
  return generation * static_cast<uint64_t>(n) + static_cast<uint64_t>(i);
}
// The e-th elite episode of generation g (E's order): the index of its reset and noise streams.
inline uint64_t EliteTask(uint64_t generation, int n, int e) { return ChildId(generation, n, e); }

}  // namespace lcerl::streams
