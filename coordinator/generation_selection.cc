#include "coordinator/generation_selection.h"

#include "coordinator/clustering.h"
#include "coordinator/elite_selection.h"

namespace lcerl::coordinator {

GenerationSelection SelectGeneration(const config::LcerlConfig& lcerl, const nn::MlpShape& actor_shape,
                                     const std::vector<PopulationMember>& population,
                                     const std::vector<float>& cluster_states, uint64_t seed, uint64_t generation,
                                     Archive* archive) {
  GenerationSelection out;
  std::vector<RankedActor> ranked;
  for (const PopulationMember& m : population) ranked.push_back({m.id, m.fitness});
  if (lcerl.clustering()) {
    for (const PopulationMember& m : population) {
      for (int64_t id : archive->Insert({m.id, m.fitness, *m.params})) out.evicted.push_back(id);
    }
    const int num_states = static_cast<int>(cluster_states.size() / actor_shape.input_dim());
    std::vector<const float*> params;
    std::vector<double> fitness;
    std::vector<int64_t> ids;
    for (const ArchiveEntry& e : archive->entries()) {
      params.push_back(e.params.data());
      fitness.push_back(e.fitness);
      ids.push_back(e.id);
    }
    const std::vector<std::vector<float>> behaviours =
        BehaviourVectors(actor_shape, params, cluster_states.data(), num_states);
    KMeansOptions kmeans;
    kmeans.clusters = lcerl.clusters();
    kmeans.restarts = lcerl.kmeans_restarts();
    kmeans.max_iterations = lcerl.kmeans_max_iterations();
    Rng kmeans_rng = Rng::Stream(seed, "kmeans", generation);
    const ClusterSelection selection = SelectByClustering(behaviours, fitness, ids, kmeans, kmeans_rng);
    out.assignment = selection.assignment;
    for (int index : selection.selected) out.archive_elites.push_back(ids[index]);
  }
  out.elites = SelectElites(out.archive_elites, ranked, lcerl.population_size());
  return out;
}

}  // namespace lcerl::coordinator
