// Clustering selection (Algorithm 2): K-means with k-means++ on behaviour vectors, best of each cluster.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/mlp.h"
#include "coordinator/clustering.h"
#include "coordinator/elite_selection.h"

namespace lcerl::coordinator {
namespace {

// Four tight groups of five points in 6 dimensions, interleaved in the input order.
struct Groups {
  std::vector<std::vector<float>> points;
  std::vector<int> group;
};

Groups MakeGroups(uint64_t seed) {
  Groups g;
  Rng rng(seed);
  const float centres[4][6] = {{5, 0, 0, 0, 0, 0}, {0, 5, 0, 0, 0, 0}, {0, 0, -5, 0, 0, 0}, {3, 3, 3, 3, 3, 3}};
  for (int i = 0; i < 20; ++i) {
    const int c = i % 4;
    std::vector<float> p(6);
    for (int d = 0; d < 6; ++d) p[d] = centres[c][d] + static_cast<float>(rng.Normal(0.0, 0.1));
    g.points.push_back(p);
    g.group.push_back(c);
  }
  return g;
}

TEST(KMeans, FindsObviousGroups) {
  const Groups g = MakeGroups(3);
  KMeansOptions options;
  options.clusters = 4;
  Rng rng = Rng::Stream(1, "kmeans");
  const KMeansResult result = KMeans(g.points, options, rng);
  ASSERT_EQ(result.assignment.size(), 20u);
  // Same group <=> same cluster.
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      EXPECT_EQ(g.group[i] == g.group[j], result.assignment[i] == result.assignment[j]) << i << " " << j;
    }
  }
  EXPECT_LT(result.inertia, 20 * 6 * 0.1 * 0.1 * 3);
}

TEST(KMeans, SameSeedSameResult) {
  const Groups g = MakeGroups(4);
  KMeansOptions options;
  Rng a = Rng::Stream(9, "kmeans"), b = Rng::Stream(9, "kmeans");
  EXPECT_EQ(KMeans(g.points, options, a).assignment, KMeans(g.points, options, b).assignment);
}

TEST(ClusterSelection, ChoosesTheBestOfEachCluster) {
  const Groups g = MakeGroups(5);
  std::vector<double> fitness(20);
  std::vector<int64_t> ids(20);
  for (int i = 0; i < 20; ++i) {
    ids[i] = 100 + i;
    fitness[i] = (i * 7) % 20;  // distinct
  }
  KMeansOptions options;
  options.clusters = 4;
  Rng rng = Rng::Stream(2, "kmeans");
  const ClusterSelection selection = SelectByClustering(g.points, fitness, ids, options, rng);
  ASSERT_EQ(selection.selected.size(), 4u);
  std::set<int> groups_seen;
  for (int s : selection.selected) {
    groups_seen.insert(g.group[s]);
    for (int i = 0; i < 20; ++i) {
      if (g.group[i] == g.group[s]) {
        EXPECT_GE(fitness[s], fitness[i]);
      }
    }
  }
  EXPECT_EQ(groups_seen.size(), 4u);
}

TEST(ClusterSelection, ArchiveNoLargerThanKIsAllChosen) {
  const std::vector<std::vector<float>> points = {{0, 0}, {0, 0.01f}, {9, 9}};
  KMeansOptions options;
  options.clusters = 4;
  Rng rng(1);
  const ClusterSelection selection = SelectByClustering(points, {1, 2, 3}, {0, 1, 2}, options, rng);
  EXPECT_EQ(selection.selected, (std::vector<int>{0, 1, 2}));
  options.clusters = 3;
  EXPECT_EQ(SelectByClustering(points, {1, 2, 3}, {0, 1, 2}, options, rng).selected, (std::vector<int>{0, 1, 2}));
}

TEST(ClusterSelection, EliteSetHasNDistinctActorsWherePossible) {
  const Groups g = MakeGroups(6);
  std::vector<double> fitness(20);
  std::vector<int64_t> ids(20);
  for (int i = 0; i < 20; ++i) {
    ids[i] = i;
    fitness[i] = i;
  }
  KMeansOptions options;
  Rng rng(3);
  const ClusterSelection selection = SelectByClustering(g.points, fitness, ids, options, rng);
  std::vector<int64_t> archive_elites;
  for (int s : selection.selected) archive_elites.push_back(ids[s]);
  // The new population is the archive's last 10 (ids 10..19), some of which are already in E_K.
  std::vector<RankedActor> population;
  for (int i = 10; i < 20; ++i) population.push_back({i, fitness[i]});
  const std::vector<int64_t> elites = SelectElites(archive_elites, population, 10);
  EXPECT_EQ(elites.size(), 10u);
  EXPECT_EQ(std::set<int64_t>(elites.begin(), elites.end()).size(), 10u);
}

TEST(BehaviourVector, IsTheActionsOnTheStatesConcatenated) {
  const nn::MlpShape shape = nn::ActorShape(3, 2, 1.5f, {8});
  std::vector<float> params(nn::ParamCount(shape));
  Rng rng(11);
  nn::InitPyTorchDefault(shape, rng, params.data());
  const std::vector<float> states = {0.1f, 0.2f, 0.3f, -1.0f, 0.5f, 2.0f};
  const std::vector<float> b = BehaviourVector(shape, params.data(), states.data(), 2);
  ASSERT_EQ(b.size(), 4u);
  nn::Mlp<float> mlp(shape, 1);
  for (int r = 0; r < 2; ++r) {
    const float* a = mlp.Forward(params.data(), states.data() + 3 * r, 1, 3);
    EXPECT_FLOAT_EQ(b[2 * r], a[0]);
    EXPECT_FLOAT_EQ(b[2 * r + 1], a[1]);
  }
}

// One network reused for the whole archive gives each actor the bits of its own fresh network.
TEST(BehaviourVector, ManyActorsOnOneNetworkGiveEachItsOwnBits) {
  const nn::MlpShape shape = nn::ActorShape(5, 3, 1.0f, {32, 32});
  Rng rng(12);
  std::vector<std::vector<float>> actors(4, std::vector<float>(nn::ParamCount(shape)));
  for (auto& a : actors) nn::InitPyTorchDefault(shape, rng, a.data());
  std::vector<float> states(37 * 5);
  for (float& v : states) v = static_cast<float>(rng.Normal());
  std::vector<const float*> params;
  for (const auto& a : actors) params.push_back(a.data());
  const std::vector<std::vector<float>> many = BehaviourVectors(shape, params, states.data(), 37);
  ASSERT_EQ(many.size(), 4u);
  for (size_t i = 0; i < actors.size(); ++i) EXPECT_EQ(many[i], BehaviourVector(shape, actors[i].data(), states.data(), 37)) << i;
  EXPECT_NE(many[0], many[1]);
}

}  // namespace
}  // namespace lcerl::coordinator
