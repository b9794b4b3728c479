#include "coordinator/clustering.h"

#include <algorithm>
#include <limits>

#include "common/nn/mlp.h"
#include "coordinator/archive.h"

namespace lcerl::coordinator {
namespace {

double SquaredDistance(const std::vector<float>& a, const std::vector<double>& centroid) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - centroid[i];
    sum += d * d;
  }
  return sum;
}

std::vector<double> ToDouble(const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); }

// k-means++ (Arthur & Vassilvitskii 2007): the first centre uniformly, each next one with probability proportional
// to the squared distance to the nearest centre chosen so far.
std::vector<std::vector<double>> SeedPlusPlus(const std::vector<std::vector<float>>& points, int k, Rng& rng) {
  const size_t n = points.size();
  std::vector<std::vector<double>> centroids;
  centroids.push_back(ToDouble(points[rng.Below(n)]));
  std::vector<double> nearest(n);
  for (size_t i = 0; i < n; ++i) nearest[i] = SquaredDistance(points[i], centroids[0]);
  while (static_cast<int>(centroids.size()) < k) {
    double total = 0;
    for (double d : nearest) total += d;
    size_t pick = n - 1;
    if (total > 0) {
      double target = rng.Uniform01() * total;
      for (size_t i = 0; i < n; ++i) {
        if (target < nearest[i]) {
          pick = i;
          break;
        }
        target -= nearest[i];
      }
    } else {
      pick = rng.Below(n);  // every point coincides with a centre
    }
    centroids.push_back(ToDouble(points[pick]));
    for (size_t i = 0; i < n; ++i) nearest[i] = std::min(nearest[i], SquaredDistance(points[i], centroids.back()));
  }
  return centroids;
}

KMeansResult Lloyd(const std::vector<std::vector<float>>& points, std::vector<std::vector<double>> centroids,
                   int max_iterations) {
  const size_t n = points.size(), dim = points[0].size();
  const int k = static_cast<int>(centroids.size());
  KMeansResult result;
  result.assignment.assign(n, -1);
  for (int iteration = 0; iteration < std::max(1, max_iterations); ++iteration) {
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      int best = 0;
      double best_d = SquaredDistance(points[i], centroids[0]);
      for (int c = 1; c < k; ++c) {
        const double d = SquaredDistance(points[i], centroids[c]);
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      if (result.assignment[i] != best) changed = true;
      result.assignment[i] = best;
    }
    if (!changed) break;
    std::vector<std::vector<double>> sums(k, std::vector<double>(dim, 0.0));
    std::vector<int> counts(k, 0);
    for (size_t i = 0; i < n; ++i) {
      const int c = result.assignment[i];
      ++counts[c];
      for (size_t j = 0; j < dim; ++j) sums[c][j] += points[i][j];
    }
    for (int c = 0; c < k; ++c) {
      if (counts[c] == 0) continue;
      for (size_t j = 0; j < dim; ++j) centroids[c][j] = sums[c][j] / counts[c];
    }
  }
  result.inertia = 0;
  for (size_t i = 0; i < n; ++i) result.inertia += SquaredDistance(points[i], centroids[result.assignment[i]]);
  return result;
}

}  // namespace

std::vector<float> BehaviourVector(const nn::MlpShape& shape, const float* params, const float* states,
                                   int num_states) {
  return std::move(BehaviourVectors(shape, {params}, states, num_states).front());
}

std::vector<std::vector<float>> BehaviourVectors(const nn::MlpShape& shape, const std::vector<const float*>& params,
                                                 const float* states, int num_states) {
  const size_t size = static_cast<size_t>(std::max(0, num_states)) * shape.output_dim();
  std::vector<std::vector<float>> behaviours(params.size(), std::vector<float>(size));
  if (num_states <= 0) return behaviours;
  nn::Mlp<float> mlp(shape, num_states);
  for (size_t i = 0; i < params.size(); ++i) {
    const float* actions = mlp.Forward(params[i], states, num_states, shape.input_dim());
    std::copy(actions, actions + size, behaviours[i].begin());
  }
  return behaviours;
}

KMeansResult KMeans(const std::vector<std::vector<float>>& points, const KMeansOptions& options, Rng& rng) {
  KMeansResult best;
  if (points.empty()) return best;
  const int k = std::max(1, std::min<int>(options.clusters, static_cast<int>(points.size())));
  best.inertia = std::numeric_limits<double>::infinity();
  for (int restart = 0; restart < std::max(1, options.restarts); ++restart) {
    KMeansResult result = Lloyd(points, SeedPlusPlus(points, k, rng), options.max_iterations);
    if (result.inertia < best.inertia) best = std::move(result);
  }
  return best;
}

ClusterSelection SelectByClustering(const std::vector<std::vector<float>>& behaviours,
                                    const std::vector<double>& fitness, const std::vector<int64_t>& ids,
                                    const KMeansOptions& options, Rng& rng) {
  ClusterSelection selection;
  const int n = static_cast<int>(behaviours.size());
  if (n <= options.clusters) {
    for (int i = 0; i < n; ++i) {
      selection.selected.push_back(i);
      selection.assignment.push_back(i);
    }
    return selection;
  }
  selection.assignment = KMeans(behaviours, options, rng).assignment;
  std::vector<int> best_of(options.clusters, -1);
  for (int i = 0; i < n; ++i) {
    int& best = best_of[selection.assignment[i]];
    if (best < 0 || BetterActor(fitness[i], ids[i], fitness[best], ids[best])) best = i;
  }
  for (int b : best_of) {
    if (b >= 0) selection.selected.push_back(b);
  }
  return selection;
}

}  // namespace lcerl::coordinator
