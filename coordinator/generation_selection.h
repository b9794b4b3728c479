// Steps 3-4 of a generation (Algorithm 1 lines 19-26), shared by the reference runner and the coordinator service:
// insert the new population into the archive, clustering selection over it (E_K), then E = E_K + the top of the
// population (elite_selection.h). With the "no clustering" ablation the archive is untouched and E = top N.
// Every draw from Rng::Stream(seed, "kmeans", generation). Not thread-safe (mutates the archive).
#pragma once

#include <cstdint>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/nn/mlp_shape.h"
#include "coordinator/archive.h"

namespace lcerl::coordinator {

struct PopulationMember {
  int64_t id = 0;
  double fitness = 0;
  const std::vector<float>* params = nullptr;  // must outlive the call
};

struct GenerationSelection {
  std::vector<int64_t> evicted;         // archive ids evicted by the insertions, in order
  std::vector<int> assignment;          // cluster of each archive entry (empty without clustering)
  std::vector<int64_t> archive_elites;  // E_K
  std::vector<int64_t> elites;          // E, in episode order
};

// cluster_states: l states from D (rows x actor input size), sampled from Rng::Stream(seed, "cluster-states",
// generation) without replacement; ignored (may be empty) without clustering.
GenerationSelection SelectGeneration(const config::LcerlConfig& lcerl, const nn::MlpShape& actor_shape,
                                     const std::vector<PopulationMember>& population,
                                     const std::vector<float>& cluster_states, uint64_t seed, uint64_t generation,
                                     Archive* archive);

}  // namespace lcerl::coordinator
