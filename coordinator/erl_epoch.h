// The new population of one ERL or PDERL generation (their SSNE.epoch, docs/baselines.md "ERL"), as a plan over
// the slots 0..N-1 of the evaluated population: which slots get a copy of an elite, which a crossover (ERL) or
// distillation (PDERL) child, which are mutated. The plan is made from the fitness values and one stream; the
// operators run after it, each from a stream of its own, so that they can run anywhere in any order and give the
// same population (ApplyErlEpoch; PDERL's operators need a critic and genetic memories: the learner's side).
//
// The steps, as their code takes them:
//   1. rank: slots by fitness, best first; ties to the higher slot (their stable sort, reversed).
//   2. offspring: N - elites tournaments of tournament_size slots drawn with replacement, each won by its best;
//      the winners without repeats, ascending; if their count is odd, one of them drawn uniformly is added again.
//   3. unselected: the slots neither elite (rank[0..elites)) nor offspring, shuffled (Fisher-Yates from the end).
//   4. elitism: each elite in rank order is copied into the first unselected slot left (or, when none is left, the
//      first offspring, which then leaves the offspring); those slots are the "new elites".
//   5. ERL: if the unselected slots left are odd in number one of them, drawn uniformly, is added again; each
//      consecutive pair (a, b) becomes a copy of a new elite (drawn uniformly) and a copy of an offspring (drawn
//      uniformly), crossed. PDERL (distillation): every unordered pair of the list new elites ++ offspring, fitter
//      first, sorted by the pair's fitness sum, descending (stable); the k-th unselected slot gets the distilled
//      child of pair k mod (number of pairs). The fitness of a new-elite slot is its elite's.
//   6. consecutive offspring pairs are crossed with crossover_probability (0 in both papers: a draw is made anyway).
//   7. every slot but the new elites is mutated with mutation_probability, one draw per slot in slot order.
// Thread safety: none needed; no shared state.
#pragma once

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"
#include "common/util/status.h"
#include "coordinator/erl_operators.h"

namespace lcerl::coordinator {

struct ErlEpochOptions {
  int elites = 1;                      // int(elite_fraction * N), at least 1 (their SSNE.__init__)
  int tournament_size = 3;
  double crossover_probability = 0.0;  // step 6
  double mutation_probability = 0.9;   // step 7
  bool distillation = false;           // step 5: PDERL's distillation instead of ERL's crossover
};

struct ErlEpochPlan {
  struct Copy {
    int from = 0, to = 0;
  };
  // ERL's step 5: slot a := copy of slot a_from, slot b := copy of slot b_from, then ErlCrossover(a, b).
  struct Crossover {
    int a = 0, b = 0, a_from = 0, b_from = 0;
  };
  // PDERL's step 5: slot to := the child distilled from slots first (the fitter) and second.
  struct Distillation {
    int to = 0, first = 0, second = 0;
  };
  std::vector<int> rank;
  std::vector<int> offspring;           // after elitism took what it needed
  std::vector<Copy> elite_copies;       // step 4, in rank order; their "to" are the new elites
  std::vector<Crossover> crossovers;    // step 5, ERL, in order
  std::vector<Distillation> distillations;  // step 5, PDERL, in order
  std::vector<std::pair<int, int>> offspring_crossovers;  // step 6, the pairs whose draw said yes
  std::vector<int> mutated;             // step 7, ascending
  int champion = 0;                     // the slot of the best individual's copy (new_elitists[0])
};

// InvalidArgument unless 1 <= elites <= N / 2 (beyond, step 4 may find no slot left for an elite's copy, or copy two
// elites into one), tournament_size >= 1 and both probabilities are in [0, 1].
Status CheckErlEpochOptions(const ErlEpochOptions& options, int population_size);

// PDERL's pairs (step 5): every unordered pair of genomes (slots; a slot may appear twice), the fitter first
// (ties: the earlier in genomes), sorted by fitness[first] + fitness[second], descending, stable.
struct DistillationPair {
  int first = 0, second = 0;
};
std::vector<DistillationPair> DistillationPairs(const std::vector<int>& genomes, const std::vector<double>& fitness);

// The plan for fitness (one value per slot, finite: the caller checks). options must pass CheckErlEpochOptions.
ErlEpochPlan PlanErlEpoch(const std::vector<double>& fitness, const ErlEpochOptions& options, Rng& rng);

// ERL's operators applied to population (the evaluated one, changed in place) as plan says, in its order: elite
// copies, crossovers (crossover k from stream crossover_stream(k)), offspring crossovers (k counting on after the
// crossovers), mutations (slot s from mutation_stream(s)). Returns the mutations' counts, summed.
ErlMutationCounts ApplyErlEpoch(const ErlEpochPlan& plan, const nn::MlpShape& shape,
                                const ErlMutationOptions& mutation,
                                const std::function<Rng(uint64_t)>& crossover_stream,
                                const std::function<Rng(uint64_t)>& mutation_stream,
                                std::vector<std::vector<float>>* population);

}  // namespace lcerl::coordinator
