#include "coordinator/erl_epoch.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <string>

namespace lcerl::coordinator {

Status CheckErlEpochOptions(const ErlEpochOptions& options, int population_size) {
  if (options.elites < 1 || 2 * options.elites > population_size)
    return Status::InvalidArgument("ERL elites must be in [1, population size / 2 = " +
                                   std::to_string(population_size / 2) + "], got " + std::to_string(options.elites));
  if (options.tournament_size < 1)
    return Status::InvalidArgument("ERL tournament size must be >= 1, got " + std::to_string(options.tournament_size));
  for (const auto& [value, name] : {std::pair{options.crossover_probability, "crossover probability"},
                                    std::pair{options.mutation_probability, "mutation probability"}}) {
    if (!(value >= 0 && value <= 1))
      return Status::InvalidArgument(std::string("ERL ") + name + " must be in [0, 1], got " + std::to_string(value));
  }
  return Status::OK();
}

std::vector<DistillationPair> DistillationPairs(const std::vector<int>& genomes, const std::vector<double>& fitness) {
  std::vector<DistillationPair> pairs;
  for (size_t i = 0; i < genomes.size(); ++i) {
    for (size_t j = i + 1; j < genomes.size(); ++j) {
      const int a = genomes[i], b = genomes[j];
      pairs.push_back(fitness[a] < fitness[b] ? DistillationPair{b, a} : DistillationPair{a, b});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [&](const DistillationPair& x, const DistillationPair& y) {
    return fitness[x.first] + fitness[x.second] > fitness[y.first] + fitness[y.second];
  });
  return pairs;
}

ErlEpochPlan PlanErlEpoch(const std::vector<double>& fitness, const ErlEpochOptions& options, Rng& rng) {
  const int n = static_cast<int>(fitness.size());
  ErlEpochPlan plan;
  // 1. Best first; ties to the higher slot.
  plan.rank.resize(n);
  for (int i = 0; i < n; ++i) plan.rank[i] = n - 1 - i;
  std::stable_sort(plan.rank.begin(), plan.rank.end(), [&](int a, int b) { return fitness[a] > fitness[b]; });
  // 2. Tournaments.
  std::set<int> winners;
  for (int t = 0; t < n - options.elites; ++t) {
    uint64_t best = static_cast<uint64_t>(n);
    for (int draw = 0; draw < options.tournament_size; ++draw) best = std::min(best, rng.Below(static_cast<uint64_t>(n)));
    winners.insert(plan.rank[best]);
  }
  std::deque<int> offspring(winners.begin(), winners.end());
  if (offspring.size() % 2 != 0) offspring.push_back(offspring[rng.Below(offspring.size())]);
  // 3. The others, shuffled.
  const std::set<int> elites(plan.rank.begin(), plan.rank.begin() + options.elites);
  std::vector<int> unselected;
  for (int slot = 0; slot < n; ++slot)
    if (!winners.count(slot) && !elites.count(slot)) unselected.push_back(slot);
  for (size_t i = unselected.size(); i > 1; --i) std::swap(unselected[i - 1], unselected[rng.Below(i)]);
  std::deque<int> left(unselected.begin(), unselected.end());
  // 4. Elitism.
  std::vector<int> new_elites;
  for (int e = 0; e < options.elites; ++e) {
    std::deque<int>& from = !left.empty() ? left : offspring;
    if (from.empty()) break;
    const int to = from.front();
    from.pop_front();
    plan.elite_copies.push_back({plan.rank[e], to});
    new_elites.push_back(to);
  }
  plan.champion = new_elites.empty() ? plan.rank[0] : new_elites[0];
  // The fitness of what each slot holds once elitism is done.
  std::vector<double> held = fitness;
  for (const auto& copy : plan.elite_copies) held[copy.to] = fitness[copy.from];
  // 5. Crossover or distillation into the slots left.
  if (!options.distillation) {
    if (left.size() % 2 != 0) left.push_back(left[rng.Below(left.size())]);
    for (size_t i = 0; i + 1 < left.size() && !new_elites.empty() && !offspring.empty(); i += 2) {
      const int a_from = new_elites[rng.Below(new_elites.size())];
      const int b_from = offspring[rng.Below(offspring.size())];
      plan.crossovers.push_back({left[i], left[i + 1], a_from, b_from});
    }
  } else {
    std::vector<int> genomes = new_elites;
    genomes.insert(genomes.end(), offspring.begin(), offspring.end());
    const std::vector<DistillationPair> pairs = DistillationPairs(genomes, held);
    for (size_t k = 0; k < left.size() && !pairs.empty(); ++k)
      plan.distillations.push_back({left[k], pairs[k % pairs.size()].first, pairs[k % pairs.size()].second});
  }
  // 6. Offspring pairs.
  for (size_t i = 0; i + 1 < offspring.size(); i += 2) {
    if (rng.Uniform01() < options.crossover_probability) plan.offspring_crossovers.emplace_back(offspring[i], offspring[i + 1]);
  }
  // 7. Mutations.
  const std::set<int> spared(new_elites.begin(), new_elites.end());
  for (int slot = 0; slot < n; ++slot) {
    if (spared.count(slot)) continue;
    if (rng.Uniform01() < options.mutation_probability) plan.mutated.push_back(slot);
  }
  plan.offspring.assign(offspring.begin(), offspring.end());
  return plan;
}

ErlMutationCounts ApplyErlEpoch(const ErlEpochPlan& plan, const nn::MlpShape& shape,
                                const ErlMutationOptions& mutation,
                                const std::function<Rng(uint64_t)>& crossover_stream,
                                const std::function<Rng(uint64_t)>& mutation_stream,
                                std::vector<std::vector<float>>* population) {
  std::vector<std::vector<float>>& pop = *population;
  for (const auto& copy : plan.elite_copies) pop[copy.to] = pop[copy.from];
  uint64_t k = 0;
  for (const auto& cross : plan.crossovers) {
    pop[cross.a] = pop[cross.a_from];
    pop[cross.b] = pop[cross.b_from];
    Rng rng = crossover_stream(k++);
    ErlCrossover(shape, rng, &pop[cross.a], &pop[cross.b]);
  }
  for (const auto& [a, b] : plan.offspring_crossovers) {
    Rng rng = crossover_stream(k++);
    ErlCrossover(shape, rng, &pop[a], &pop[b]);
  }
  ErlMutationCounts total;
  for (int slot : plan.mutated) {
    Rng rng = mutation_stream(static_cast<uint64_t>(slot));
    const ErlMutationCounts c = ErlMutate(shape, mutation, rng, &pop[slot]);
    total.matrices += c.matrices, total.normal += c.normal, total.super += c.super, total.reset += c.reset;
  }
  return total;
}

}  // namespace lcerl::coordinator
