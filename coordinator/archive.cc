#include "coordinator/archive.h"

#include <cmath>
#include <utility>

namespace lcerl::coordinator {

bool BetterActor(double fitness_a, int64_t id_a, double fitness_b, int64_t id_b) {
  const bool nan_a = std::isnan(fitness_a), nan_b = std::isnan(fitness_b);
  if (nan_a != nan_b) return nan_b;
  if (!nan_a && fitness_a != fitness_b) return fitness_a > fitness_b;
  return id_a > id_b;
}

Archive::Archive(int capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

std::vector<int64_t> Archive::Insert(ArchiveEntry entry) {
  entries_.push_back(std::move(entry));
  std::vector<int64_t> evicted;
  while (size() > capacity_) {
    size_t worst = 0;
    for (size_t i = 1; i < entries_.size(); ++i) {
      const ArchiveEntry& w = entries_[worst];
      if (BetterActor(w.fitness, w.id, entries_[i].fitness, entries_[i].id)) worst = i;
    }
    evicted.push_back(entries_[worst].id);
    entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  return evicted;
}

const ArchiveEntry* Archive::Best() const {
  const ArchiveEntry* best = nullptr;
  for (const ArchiveEntry& e : entries_) {
    if (best == nullptr || BetterActor(e.fitness, e.id, best->fitness, best->id)) best = &e;
  }
  return best;
}

const ArchiveEntry* Archive::Find(int64_t id) const {
  for (const ArchiveEntry& e : entries_) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

bool Archive::AddEvaluation(int64_t id, double episode_return) {
  for (ArchiveEntry& e : entries_) {
    if (e.id != id) continue;
    e.fitness += (episode_return - e.fitness) / (e.evaluations + 1);
    ++e.evaluations;
    return true;
  }
  return false;
}

}  // namespace lcerl::coordinator
