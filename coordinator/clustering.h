// Clustering selection over the archive (Algorithm 2): behaviour vectors b(pi) = pi's actions on l states sampled
// from D, concatenated (paper III-D); K-means (Euclidean, k-means++ seeding, several restarts, Lloyd iterations)
// over them; the highest-fitness actor of each non-empty cluster (BetterActor order). With |A| <= K every actor is
// chosen (Algorithm 2 cannot form K clusters). Pure functions over plain data; every draw from the caller's Rng;
// thread-safe for distinct arguments.
#pragma once

#include <cstdint>
#include <vector>

#include "common/nn/mlp_shape.h"
#include "common/rng/rng.h"

namespace lcerl::coordinator {

// The actor's noise-free actions on states (num_states x shape.input_dim(), row-major), concatenated: a vector of
// num_states * shape.output_dim() floats.
std::vector<float> BehaviourVector(const nn::MlpShape& shape, const float* params, const float* states,
                                   int num_states);
// BehaviourVector of each actor (params[i]: its parameters) on the same states, one network's buffers for all:
// a fresh network per actor cost more in zeroing and page faults than its forward pass did.
std::vector<std::vector<float>> BehaviourVectors(const nn::MlpShape& shape, const std::vector<const float*>& params,
                                                 const float* states, int num_states);

struct KMeansOptions {
  int clusters = 4;          // K
  int restarts = 10;         // independent k-means++ seedings; the lowest inertia wins (first on ties)
  int max_iterations = 100;  // Lloyd iterations per restart (stops early when assignments repeat)
};

struct KMeansResult {
  std::vector<int> assignment;  // [num_points] cluster index in [0, clusters)
  double inertia = 0;           // sum of squared distances to the assigned centroid
};

// points: num_points x dim, row-major. clusters is capped at num_points. Nearest-centroid ties go to the lower
// cluster index; a cluster left empty keeps its previous centroid.
KMeansResult KMeans(const std::vector<std::vector<float>>& points, const KMeansOptions& options, Rng& rng);

struct ClusterSelection {
  std::vector<int> selected;    // indices into the candidates, best of each non-empty cluster, by cluster index
  std::vector<int> assignment;  // [num_candidates] cluster of each; all 0..n-1 distinct when n <= K
};

// Algorithm 2 lines 6-7 on behaviour vectors, with fitness and ids for the BetterActor order.
ClusterSelection SelectByClustering(const std::vector<std::vector<float>>& behaviours,
                                    const std::vector<double>& fitness, const std::vector<int64_t>& ids,
                                    const KMeansOptions& options, Rng& rng);

}  // namespace lcerl::coordinator
