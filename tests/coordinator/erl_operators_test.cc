// ERL's crossover and mutation (coordinator/erl_operators.h) and the SSNE epoch's plan (coordinator/erl_epoch.h):
// the operators against a plain [out][in] model of the network fed the same draws (which weights change, to what),
// the plan against hand-worked fitness lists and the invariants of their code.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "common/nn/flat_params.h"
#include "coordinator/erl_epoch.h"
#include "coordinator/erl_operators.h"

namespace lcerl::coordinator {
namespace {

// A 3 -> 4 -> 2 actor: 12 + 4 + 8 + 2 = 26 parameters.
nn::MlpShape SmallActor() { return nn::ActorShape(3, 2, 1.0f, {4}); }

std::vector<float> Distinct(const nn::MlpShape& shape, float base) {
  std::vector<float> p(nn::ParamCount(shape));
  for (size_t i = 0; i < p.size(); ++i) p[i] = base + static_cast<float>(i);
  return p;
}

// The network as PyTorch holds it: per layer W[out][in] and b[out].
struct Layers {
  std::vector<std::vector<std::vector<float>>> w;
  std::vector<std::vector<float>> b;
};

Layers Unflatten(const nn::MlpShape& shape, const std::vector<float>& flat) {
  Layers layers;
  const auto offsets = nn::ComputeLayerOffsets(shape);
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int in = shape.sizes[l], out = shape.sizes[l + 1];
    layers.w.emplace_back(out, std::vector<float>(in));
    layers.b.emplace_back(out);
    for (int o = 0; o < out; ++o) {
      for (int i = 0; i < in; ++i) layers.w[l][o][i] = flat[offsets[l].weight + i * out + o];
      layers.b[l][o] = flat[offsets[l].bias + o];
    }
  }
  return layers;
}

TEST(ErlCrossoverTest, CopiesWholeRowsAndSingleBiasesOneWayAsTheDrawsSay) {
  const nn::MlpShape shape = SmallActor();
  std::vector<float> a = Distinct(shape, 0), b = Distinct(shape, 1000);
  Layers ea = Unflatten(shape, a), eb = Unflatten(shape, b);
  Rng rng(42), replay(42);
  ErlCrossover(shape, rng, &a, &b);
  // The same draws, applied to the [out][in] model as their crossover_inplace does.
  int copies = 0;
  for (int l = 0; l < shape.num_layers(); ++l) {
    const uint64_t out = static_cast<uint64_t>(shape.sizes[l + 1]);
    const uint64_t rows = replay.Below(2 * out);
    for (uint64_t c = 0; c < rows; ++c, ++copies) {
      const bool into_a = replay.Uniform01() < 0.5;
      const uint64_t o = replay.Below(out);
      if (into_a) ea.w[l][o] = eb.w[l][o];
      else eb.w[l][o] = ea.w[l][o];
    }
    const uint64_t biases = replay.Below(out);
    for (uint64_t c = 0; c < biases; ++c, ++copies) {
      const bool into_a = replay.Uniform01() < 0.5;
      const uint64_t o = replay.Below(out);
      if (into_a) ea.b[l][o] = eb.b[l][o];
      else eb.b[l][o] = ea.b[l][o];
    }
  }
  ASSERT_GT(copies, 0) << "seed 42 should copy something; pick another";
  const Layers ga = Unflatten(shape, a), gb = Unflatten(shape, b);
  EXPECT_EQ(ga.w, ea.w);
  EXPECT_EQ(ga.b, ea.b);
  EXPECT_EQ(gb.w, eb.w);
  EXPECT_EQ(gb.b, eb.b);
  EXPECT_EQ(rng.NextU64(), replay.NextU64()) << "the operator made more or fewer draws than the model";
}

TEST(ErlCrossoverTest, OverManySeedsRowsStayWholeAndValuesStayInTheirPlace) {
  const nn::MlpShape shape = SmallActor();
  const std::vector<float> a0 = Distinct(shape, 0), b0 = Distinct(shape, 1000);
  int changed_runs = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    std::vector<float> a = a0, b = b0;
    Rng rng(seed);
    ErlCrossover(shape, rng, &a, &b);
    changed_runs += a != a0 || b != b0;
    const Layers la = Unflatten(shape, a), lb = Unflatten(shape, b), la0 = Unflatten(shape, a0),
                 lb0 = Unflatten(shape, b0);
    for (int l = 0; l < shape.num_layers(); ++l) {
      for (size_t o = 0; o < la.w[l].size(); ++o) {
        for (const auto* row : {&la.w[l][o], &lb.w[l][o]})
          EXPECT_TRUE(*row == la0.w[l][o] || *row == lb0.w[l][o]) << "a row was split, seed " << seed;
        for (float v : {la.b[l][o], lb.b[l][o]})
          EXPECT_TRUE(v == la0.b[l][o] || v == lb0.b[l][o]) << "a bias moved between positions, seed " << seed;
      }
    }
  }
  EXPECT_GT(changed_runs, 150);  // only U{0..2out-1} = 0 for every layer leaves both as they were
}

TEST(ErlMutationTest, ChangesOnlyTheDrawnWeightsByTheDrawnAmountsAndNeverABias) {
  const nn::MlpShape shape = SmallActor();
  const ErlMutationOptions options;
  int checked = 0;  // a small net draws few weights: 3x4 gives U{0, 1} draws, 4x2 U{0} (ceil(0.1 n) - 1 at most)
  for (uint64_t seed = 0; seed < 200; ++seed) {
    std::vector<float> p = Distinct(shape, 0.5f);
    Layers expected = Unflatten(shape, p);
    Rng rng(seed), replay(seed);
    const ErlMutationCounts counts = ErlMutate(shape, options, rng, &p);
    ErlMutationCounts replayed;
    for (int l = 0; l < shape.num_layers(); ++l) {
      const uint64_t in = shape.sizes[l], out = shape.sizes[l + 1];
      const double gate = 2 * replay.Uniform01();
      if (replay.Uniform01() >= gate) continue;
      ++replayed.matrices;
      const uint64_t bound = static_cast<uint64_t>(std::ceil(0.1 * static_cast<double>(in * out)));
      const uint64_t draws = replay.Below(bound);
      for (uint64_t d = 0; d < draws; ++d) {
        const uint64_t o = replay.Below(out), i = replay.Below(in);
        double w = expected.w[l][o][i];
        const double kind = replay.Uniform01();
        if (kind < 0.05) w += replay.Normal() * 10 * w, ++replayed.super;
        else if (kind < 0.10) w = replay.Normal(), ++replayed.reset;
        else w += replay.Normal() * 0.1 * w, ++replayed.normal;
        expected.w[l][o][i] = static_cast<float>(std::clamp(w, -1e6, 1e6));
        ++checked;
      }
    }
    const Layers got = Unflatten(shape, p);
    EXPECT_EQ(got.w, expected.w) << "seed " << seed;
    EXPECT_EQ(got.b, Unflatten(shape, Distinct(shape, 0.5f)).b) << "a bias changed, seed " << seed;
    EXPECT_EQ(counts.matrices, replayed.matrices);
    EXPECT_EQ(counts.normal, replayed.normal);
    EXPECT_EQ(counts.super, replayed.super);
    EXPECT_EQ(counts.reset, replayed.reset);
  }
  EXPECT_GT(checked, 40);
}

TEST(ErlMutationTest, KindsAndSizesFollowTheirConstantsOnABigNetwork) {
  const nn::MlpShape shape = nn::ActorShape(17, 6, 1.0f, {256, 256});
  const ErlMutationOptions options;
  std::vector<float> p0(nn::ParamCount(shape), 0.25f);
  int matrices = 0, layers = 0;
  ErlMutationCounts total;
  std::vector<double> normal_relative;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    std::vector<float> p = p0;
    Rng rng(seed);
    const ErlMutationCounts c = ErlMutate(shape, options, rng, &p);
    matrices += c.matrices, layers += shape.num_layers();
    total.normal += c.normal, total.super += c.super, total.reset += c.reset;
    for (size_t i = 0; i < p.size(); ++i) {
      const double rel = (p[i] - p0[i]) / p0[i];
      if (p[i] != p0[i] && std::abs(rel) < 0.6) normal_relative.push_back(rel);
    }
  }
  const double draws = total.normal + total.super + total.reset;
  EXPECT_NEAR(static_cast<double>(matrices) / layers, 0.75, 0.05);  // P(U < 2u) = 3/4
  EXPECT_NEAR(total.super / draws, 0.05, 0.005);
  EXPECT_NEAR(total.reset / draws, 0.05, 0.005);
  double sq = 0;
  for (double r : normal_relative) sq += r * r;
  EXPECT_NEAR(std::sqrt(sq / normal_relative.size()), 0.1, 0.01) << "normal mutations: w += N(0, (0.1 w)^2)";
}

TEST(ErlEpochTest, RankIsBestFirstWithTiesToTheHigherSlot) {
  ErlEpochOptions options;
  Rng rng(1);
  const ErlEpochPlan plan = PlanErlEpoch({1, 3, 3, 0, 2}, options, rng);
  EXPECT_EQ(plan.rank, (std::vector<int>{2, 1, 4, 0, 3}));
}

TEST(ErlEpochTest, TheTournamentsAreWonByTheBestOfThreeDrawsWithReplacement) {
  const std::vector<double> fitness = {5, 9, 1, 7, 3, 0, 8, 2, 6, 4};  // rank: 1 6 3 8 0 9 4 7 2 5
  ErlEpochOptions options;
  options.elites = 2;
  Rng rng(7), replay(7);
  const ErlEpochPlan plan = PlanErlEpoch(fitness, options, rng);
  std::set<int> winners;
  for (int t = 0; t < 8; ++t) {
    uint64_t best = 10;
    for (int d = 0; d < 3; ++d) best = std::min(best, replay.Below(10));
    winners.insert(plan.rank[best]);
  }
  // Elitism took offspring only if no unselected slot was left; here the winners are few enough that it did not.
  std::vector<int> expected(winners.begin(), winners.end());
  if (expected.size() % 2 != 0) expected.push_back(expected[replay.Below(expected.size())]);
  ASSERT_LE(winners.size() + 2, 8u);
  EXPECT_EQ(plan.offspring, expected);
}

TEST(ErlEpochTest, EveryPlanKeepsTheirInvariants) {
  std::map<int, int> best_slot_offspring;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    Rng fit(seed + 1000);
    std::vector<double> fitness(10);
    for (double& f : fitness) f = fit.Uniform(-100, 100);
    for (bool distillation : {false, true}) {
      ErlEpochOptions options;
      options.elites = 1 + static_cast<int>(seed % 3);
      options.distillation = distillation;
      Rng rng(seed);
      const ErlEpochPlan plan = PlanErlEpoch(fitness, options, rng);
      ASSERT_EQ(plan.elite_copies.size(), static_cast<size_t>(options.elites));
      std::set<int> new_elites;
      for (int e = 0; e < options.elites; ++e) {
        EXPECT_EQ(plan.elite_copies[e].from, plan.rank[e]);
        new_elites.insert(plan.elite_copies[e].to);
      }
      EXPECT_EQ(new_elites.size(), plan.elite_copies.size()) << "two elites copied into one slot";
      EXPECT_EQ(plan.champion, plan.elite_copies[0].to);
      for (int m : plan.mutated) EXPECT_FALSE(new_elites.count(m)) << "a new elite was mutated";
      EXPECT_TRUE(std::is_sorted(plan.mutated.begin(), plan.mutated.end()));
      std::set<int> written;  // slots that receive a child
      for (const auto& c : plan.crossovers) {
        EXPECT_TRUE(new_elites.count(c.a_from)) << "crossover's first parent is not a new elite";
        EXPECT_NE(std::find(plan.offspring.begin(), plan.offspring.end(), c.b_from), plan.offspring.end());
        written.insert(c.a), written.insert(c.b);
      }
      std::vector<double> held = fitness;
      for (const auto& c : plan.elite_copies) held[c.to] = fitness[c.from];
      for (const auto& d : plan.distillations) {
        EXPECT_GE(held[d.first], held[d.second]) << "the fitter parent is not first";
        for (int parent : {d.first, d.second}) {
          EXPECT_TRUE(new_elites.count(parent) ||
                      std::find(plan.offspring.begin(), plan.offspring.end(), parent) != plan.offspring.end())
              << "a distillation parent is neither a new elite nor an offspring";
        }
        written.insert(d.to);
      }
      for (int w : written) {
        EXPECT_FALSE(new_elites.count(w)) << "a child overwrote a new elite";
        EXPECT_EQ(std::find(plan.offspring.begin(), plan.offspring.end(), w), plan.offspring.end())
            << "a child overwrote an offspring";
      }
      EXPECT_TRUE(distillation ? plan.crossovers.empty() : plan.distillations.empty());
      EXPECT_TRUE(plan.offspring_crossovers.empty()) << "crossover_probability 0";
      if (!distillation)
        best_slot_offspring[std::count(plan.offspring.begin(), plan.offspring.end(), plan.rank[0]) > 0]++;
    }
  }
  // With 9 or fewer tournaments of 3 among 10, the best wins at least one almost always.
  EXPECT_GT(best_slot_offspring[1], 250);
}

TEST(ErlEpochTest, DistillationPairsAreFitterFirstByDescendingSum) {
  const std::vector<double> fitness = {10, 40, 30, 20};
  const auto pairs = DistillationPairs({0, 1, 2}, fitness);
  ASSERT_EQ(pairs.size(), 3u);
  // (1,2): 70, (1,0): 50, (2,0): 40
  EXPECT_EQ(pairs[0].first, 1);
  EXPECT_EQ(pairs[0].second, 2);
  EXPECT_EQ(pairs[1].first, 1);
  EXPECT_EQ(pairs[1].second, 0);
  EXPECT_EQ(pairs[2].first, 2);
  EXPECT_EQ(pairs[2].second, 0);
  // Equal sums keep their order of making; equal fitness puts the earlier first.
  const auto ties = DistillationPairs({3, 0, 3}, {5, 0, 0, 5});
  ASSERT_EQ(ties.size(), 3u);
  EXPECT_EQ(ties[0].first, 3);  // (3,0) sum 10
  EXPECT_EQ(ties[0].second, 0);
  EXPECT_EQ(ties[1].first, 3);  // (3,3) sum 10, after (3,0)
  EXPECT_EQ(ties[1].second, 3);
}

TEST(ErlEpochTest, ApplyingThePlanCopiesCrossesAndMutatesAsPlanned) {
  const nn::MlpShape shape = SmallActor();
  std::vector<std::vector<float>> pop;
  std::vector<double> fitness;
  for (int i = 0; i < 10; ++i) pop.push_back(Distinct(shape, 100.0f * i)), fitness.push_back(i % 4 * 10.0 + i);
  ErlEpochOptions options;
  options.elites = 2;
  Rng rng(3);
  const ErlEpochPlan plan = PlanErlEpoch(fitness, options, rng);
  const auto before = pop;
  auto stream = [](const char* name) { return [name](uint64_t k) { return Rng::Stream(9, name, k); }; };
  ApplyErlEpoch(plan, shape, ErlMutationOptions{}, stream("x"), stream("m"), &pop);
  // The new elites hold exact copies of their elites.
  for (const auto& c : plan.elite_copies) EXPECT_EQ(pop[c.to], before[c.from]);
  // A slot neither written nor mutated is unchanged; a crossover child is made only of its parents' values.
  std::set<int> touched(plan.mutated.begin(), plan.mutated.end());
  for (const auto& c : plan.elite_copies) touched.insert(c.to);
  for (const auto& c : plan.crossovers) {
    touched.insert(c.a), touched.insert(c.b);
    if (std::count(plan.mutated.begin(), plan.mutated.end(), c.a) || c.a == c.b) continue;
    for (size_t i = 0; i < pop[c.a].size(); ++i)
      EXPECT_TRUE(pop[c.a][i] == before[c.a_from][i] || pop[c.a][i] == before[c.b_from][i]);
  }
  for (int s = 0; s < 10; ++s) {
    if (touched.count(s)) continue;
    EXPECT_EQ(pop[s], before[s]) << "slot " << s;
  }
  // Deterministic: the same plan and streams give the same population.
  auto again = before;
  ApplyErlEpoch(plan, shape, ErlMutationOptions{}, stream("x"), stream("m"), &again);
  EXPECT_EQ(again, pop);
}

TEST(ErlEpochTest, BadOptionsAreRefusedNamingTheField) {
  ErlEpochOptions options;
  options.elites = 10;
  EXPECT_NE(CheckErlEpochOptions(options, 10).ToString().find("elites"), std::string::npos);
  options.elites = 1;
  options.mutation_probability = 1.5;
  EXPECT_NE(CheckErlEpochOptions(options, 10).ToString().find("mutation probability"), std::string::npos);
  options.mutation_probability = 0.9;
  EXPECT_TRUE(CheckErlEpochOptions(options, 10).ok());
}

}  // namespace
}  // namespace lcerl::coordinator
