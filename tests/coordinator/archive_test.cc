// The archive (Algorithm 1 lines 19-22) and the elite set E (line 26).
#include <gtest/gtest.h>

#include <algorithm>

#include "coordinator/archive.h"
#include "coordinator/elite_selection.h"

namespace lcerl::coordinator {
namespace {

std::vector<int64_t> Ids(const Archive& archive) {
  std::vector<int64_t> ids;
  for (const ArchiveEntry& e : archive.entries()) ids.push_back(e.id);
  return ids;
}

TEST(Archive, NeverHoldsMoreThanCapacityAndEvictsTheLowest) {
  Archive archive(3);
  EXPECT_TRUE(archive.Insert({0, 5.0, {}}).empty());
  EXPECT_TRUE(archive.Insert({1, 1.0, {}}).empty());
  EXPECT_TRUE(archive.Insert({2, 9.0, {}}).empty());
  EXPECT_EQ(archive.Insert({3, 7.0, {}}), std::vector<int64_t>{1});
  EXPECT_EQ(Ids(archive), (std::vector<int64_t>{0, 2, 3}));
  // A newcomer worse than everything is evicted at once.
  EXPECT_EQ(archive.Insert({4, 0.5, {}}), std::vector<int64_t>{4});
  EXPECT_EQ(archive.size(), 3);
  for (int i = 5; i < 50; ++i) {
    archive.Insert({i, static_cast<double>(i % 7), {}});
    EXPECT_LE(archive.size(), 3);
  }
  EXPECT_EQ(archive.Best()->id, 2);  // fitness 9 is never beaten by i % 7
}

TEST(Archive, TiesEvictTheOldest) {
  Archive archive(2);
  archive.Insert({10, 1.0, {}});
  archive.Insert({11, 1.0, {}});
  EXPECT_EQ(archive.Insert({12, 1.0, {}}), std::vector<int64_t>{10});
  EXPECT_EQ(archive.Insert({13, 1.0, {}}), std::vector<int64_t>{11});
  EXPECT_EQ(Ids(archive), (std::vector<int64_t>{12, 13}));
  EXPECT_EQ(archive.Best()->id, 13);  // ties: the newest is the better
}

TEST(Archive, KeepsParametersAndFindsById) {
  Archive archive(2);
  archive.Insert({7, 2.0, {1.0f, 2.0f}});
  ASSERT_NE(archive.Find(7), nullptr);
  EXPECT_EQ(archive.Find(7)->params, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(archive.Find(8), nullptr);
}

TEST(Archive, AddEvaluationKeepsTheMeanOfEveryEvaluation) {
  Archive archive(3);
  archive.Insert({0, 300.0, {}});  // a lucky first evaluation
  archive.Insert({1, 200.0, {}});
  EXPECT_EQ(archive.Best()->id, 0);
  EXPECT_TRUE(archive.AddEvaluation(0, 100.0));  // (300 + 100) / 2
  EXPECT_DOUBLE_EQ(archive.Find(0)->fitness, 200.0);
  EXPECT_TRUE(archive.AddEvaluation(0, 50.0));   // (300 + 100 + 50) / 3
  EXPECT_DOUBLE_EQ(archive.Find(0)->fitness, 150.0);
  EXPECT_EQ(archive.Find(0)->evaluations, 3);
  EXPECT_EQ(archive.Best()->id, 1);  // the steadier entry is the best now
  EXPECT_FALSE(archive.AddEvaluation(7, 1.0));
  // The re-evaluated fitness is what eviction sees.
  archive.Insert({2, 180.0, {}});
  EXPECT_EQ(archive.Insert({3, 175.0, {}}), std::vector<int64_t>{0});
}

TEST(EliteSelection, ArchiveElitesThenTopOfPopulationSkippingDuplicates) {
  const std::vector<RankedActor> population = {{20, 1.0}, {21, 8.0}, {22, 3.0}, {23, 8.0}, {24, 5.0}, {25, 2.0}};
  // E_K holds 23 (also in the population) and two older archive actors.
  const std::vector<int64_t> elites = SelectElites({5, 23, 9}, population, 6);
  EXPECT_EQ(elites, (std::vector<int64_t>{5, 23, 9, 21, 24, 22}));
}

TEST(EliteSelection, NoClusteringIsTopNOfPopulation) {
  const std::vector<RankedActor> population = {{0, 1.0}, {1, 4.0}, {2, 3.0}};
  EXPECT_EQ(SelectElites({}, population, 3), (std::vector<int64_t>{1, 2, 0}));
  EXPECT_EQ(SelectElites({}, population, 2), (std::vector<int64_t>{1, 2}));
}

TEST(EliteSelection, FewerThanNWhenThereAreNotEnoughDistinctActors) {
  const std::vector<RankedActor> population = {{0, 1.0}, {1, 4.0}};
  EXPECT_EQ(SelectElites({1, 0}, population, 4), (std::vector<int64_t>{1, 0}));
}

}  // namespace
}  // namespace lcerl::coordinator
