#include "coordinator/elite_selection.h"

#include <algorithm>

#include "coordinator/archive.h"

namespace lcerl::coordinator {

std::vector<int64_t> SelectElites(const std::vector<int64_t>& archive_elites, const std::vector<RankedActor>& population,
                                  int elite_count) {
  std::vector<int64_t> elites;
  for (int64_t id : archive_elites) {
    if (static_cast<int>(elites.size()) >= elite_count) break;
    if (std::find(elites.begin(), elites.end(), id) == elites.end()) elites.push_back(id);
  }
  std::vector<RankedActor> ranked = population;
  std::stable_sort(ranked.begin(), ranked.end(), [](const RankedActor& a, const RankedActor& b) {
    return BetterActor(a.fitness, a.id, b.fitness, b.id);
  });
  for (const RankedActor& actor : ranked) {
    if (static_cast<int>(elites.size()) >= elite_count) break;
    if (std::find(elites.begin(), elites.end(), actor.id) == elites.end()) elites.push_back(actor.id);
  }
  return elites;
}

}  // namespace lcerl::coordinator
