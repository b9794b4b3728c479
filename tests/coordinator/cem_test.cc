// CEM-RL's sepCEM (coordinator/cem.h): the update against values worked by hand, the antithetic samples, the
// damping's decay, and the distribution's pull towards better samples.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coordinator/cem.h"

namespace lcerl::coordinator {
namespace {

CemOptions FourWithTwoParents() {
  CemOptions o;
  o.population = 4;
  o.parents = 2;
  return o;
}

TEST(SepCemTest, TellRefitsMeanAndVarianceToTheBestHalfAsWorkedByHand) {
  SepCem cem({1.0f, -2.0f}, FourWithTwoParents());
  // Weights log(3/1), log(3/2), normalised: 0.730423, 0.269577.
  ASSERT_EQ(cem.weights().size(), 2u);
  EXPECT_NEAR(cem.weights()[0], 0.7304227103, 1e-9);
  EXPECT_NEAR(cem.weights()[1], 0.2695772897, 1e-9);
  // Best: sample 2 (5), then sample 0 (3).
  cem.Tell({{1.5f, -2.0f}, {0.5f, -1.0f}, {2.0f, -3.0f}, {1.0f, -2.5f}}, {3.0, 1.0, 5.0, -1.0});
  // damping 0.95 * 1e-3 + 0.05 * 1e-5; mean 0.7304 * 2.0 + 0.2696 * 1.5 = 1.8652, ...;
  // variance (0.7304 * (2 - 1)^2 + 0.2696 * (1.5 - 1)^2) / 2 + damping = 0.39986, ...
  EXPECT_NEAR(cem.damping(), 0.0009505, 1e-12);
  EXPECT_NEAR(cem.mean()[0], 1.8652113552, 1e-6);
  EXPECT_NEAR(cem.mean()[1], -2.7304227103, 1e-6);
  EXPECT_NEAR(cem.variance()[0], 0.3998590164, 1e-6);
  EXPECT_NEAR(cem.variance()[1], 0.3661618552, 1e-6);
}

TEST(SepCemTest, WithoutTheirExtraFactorTheVarianceIsThePlainWeightedOne) {
  CemOptions o = FourWithTwoParents();
  o.divide_variance_by_parents = false;
  SepCem cem({1.0f, -2.0f}, o);
  cem.Tell({{1.5f, -2.0f}, {0.5f, -1.0f}, {2.0f, -3.0f}, {1.0f, -2.5f}}, {3.0, 1.0, 5.0, -1.0});
  EXPECT_NEAR(cem.variance()[0], 2 * (0.3998590164 - 0.0009505) + 0.0009505, 1e-6);
}

TEST(SepCemTest, SamplesAreAntitheticPairsAroundTheMeanWithItsSpread) {
  CemOptions o;
  const int n = 2000;
  SepCem cem(std::vector<float>(n, 0.5f), o);
  Rng rng(11);
  const auto x = cem.Ask(rng);
  ASSERT_EQ(x.size(), 10u);
  double sq = 0;
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(x[k][i] + x[k + 5][i], 1.0f, 1e-6) << "sample " << k << " and its mirror";
      sq += (x[k][i] - 0.5) * (x[k][i] - 0.5);
    }
  }
  EXPECT_NEAR(sq / (5.0 * n), 1e-3, 1e-4) << "initial variance 1e-3";
  Rng same(11);
  EXPECT_EQ(cem.Ask(same), x) << "the same stream gives the same population";
}

TEST(SepCemTest, DampingDecaysTowardsItsLimitAndBoundsTheVarianceFromBelow) {
  SepCem cem({0.0f}, FourWithTwoParents());
  for (int t = 0; t < 400; ++t) cem.Tell({{0.0f}, {0.0f}, {0.0f}, {0.0f}}, {1, 2, 3, 4});
  EXPECT_NEAR(cem.damping(), 1e-5, 1e-10);  // 1e-5 + 0.95^400 (1e-3 - 1e-5)
  EXPECT_NEAR(cem.variance()[0], 1e-5, 1e-10) << "identical samples: only the damping is left";
}

TEST(SepCemTest, TheMeanClimbsAQuadraticFromSamplesAndFitnessAlone) {
  // maximise -(x - 3)^2 per coordinate: the mean should reach 3 from 0. Without their extra 1/parents factor:
  // with it the variance shrinks about fivefold per generation and the mean stalls halfway (1.4-1.9 here), which
  // the damping alone does not undo; in CEM-RL the TD3 steps on half the population move it instead.
  CemOptions o;
  o.initial_variance = 1.0;
  o.divide_variance_by_parents = false;
  SepCem cem(std::vector<float>(4, 0.0f), o);
  Rng rng(5);
  for (int g = 0; g < 60; ++g) {
    const auto x = cem.Ask(rng);
    std::vector<double> f;
    for (const auto& s : x) {
      double v = 0;
      for (float xi : s) v -= (xi - 3.0) * (xi - 3.0);
      f.push_back(v);
    }
    cem.Tell(x, f);
  }
  for (double m : cem.mean()) EXPECT_NEAR(m, 3.0, 0.1);
}

TEST(SepCemTest, BadOptionsAreRefusedNamingTheField) {
  CemOptions o;
  o.population = 7;
  EXPECT_NE(CheckCemOptions(o).ToString().find("population"), std::string::npos);
  o = CemOptions{};
  o.parents = 11;
  EXPECT_NE(CheckCemOptions(o).ToString().find("parents"), std::string::npos);
  o = CemOptions{};
  o.damping_decay = 1.0;
  EXPECT_NE(CheckCemOptions(o).ToString().find("damping_decay"), std::string::npos);
  o = CemOptions{};
  o.initial_variance = std::nan("");
  EXPECT_NE(CheckCemOptions(o).ToString().find("initial_variance"), std::string::npos);
  EXPECT_TRUE(CheckCemOptions(CemOptions{}).ok());
}

}  // namespace
}  // namespace lcerl::coordinator
