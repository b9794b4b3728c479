// Archive: the fixed-capacity store of mutated actors and their fitness (Algorithm 1 lines 19-22). Insert adds an
// entry and, while size() > capacity, evicts the worst: lowest fitness, ties broken towards the oldest (lowest id),
// since the archive keeps "the most recent and high-performing actors" (paper III-A). Fitness is never
// re-evaluated unless the run asks for it (AddEvaluation, lcerl.archive_reevaluation). Entries stay in insertion order. Not thread-safe; const methods may run concurrently.
#pragma once

#include <cstdint>
#include <vector>

namespace lcerl::coordinator {

struct ArchiveEntry {
  int64_t id = 0;             // unique, increasing with creation (generation * N + child index)
  double fitness = 0;         // as evaluated when the actor was made (the mean of evaluations, if re-evaluated)
  std::vector<float> params;  // flat actor parameters (common/nn/flat_params.h)
  int evaluations = 1;        // how many evaluations fitness is the mean of
};

// a is better than b: higher fitness, ties to the newer (higher id). The one ordering used for eviction, for the
// best archive actor and for elite ranking, so that every choice is deterministic. NaN fitness ranks lowest.
bool BetterActor(double fitness_a, int64_t id_a, double fitness_b, int64_t id_b);

class Archive {
 public:
  explicit Archive(int capacity);  // capacity >= 1 (AZ)

  // Inserts entry (its id must be new) and returns the ids evicted, possibly including entry.id itself.
  std::vector<int64_t> Insert(ArchiveEntry entry);

  int capacity() const { return capacity_; }
  int size() const { return static_cast<int>(entries_.size()); }
  bool empty() const { return entries_.empty(); }
  const std::vector<ArchiveEntry>& entries() const { return entries_; }
  // The best entry by BetterActor; nullptr if empty.
  const ArchiveEntry* Best() const;
  // The entry with this id; nullptr if absent.
  const ArchiveEntry* Find(int64_t id) const;
  // lcerl.archive_reevaluation: folds one more evaluation (an episode return) into entry id's fitness, which
  // becomes the mean of all its evaluations. false if there is no such entry.
  bool AddEvaluation(int64_t id, double episode_return);

 private:
  int capacity_;
  std::vector<ArchiveEntry> entries_;
};

}  // namespace lcerl::coordinator
