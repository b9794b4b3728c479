// The elite set E of Algorithm 1 line 26: E = E_K (from the archive, clustering selection) followed by the top of
// the new population in BetterActor order, skipping actors already in E_K, until |E| = elite_count or the
// population runs out (spec step 4: "|E| = N where possible"). With the "no clustering" ablation E_K is empty and
// E = top N of the population. Pure function; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

namespace lcerl::coordinator {

struct RankedActor {
  int64_t id = 0;
  double fitness = 0;
};

// Ids of E in episode order: E_K's as given, then the chosen population members best first.
std::vector<int64_t> SelectElites(const std::vector<int64_t>& archive_elites, const std::vector<RankedActor>& population,
                                  int elite_count);

}  // namespace lcerl::coordinator
