// DOPM (paper eqs. 2-6) and the plain proximal ablation on a tiny actor with stub fitness functions.
#include <gtest/gtest.h>

#include <cmath>

#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/nn/mlp.h"
#include "rollout_worker/dopm.h"

namespace lcerl::rollout_worker {
namespace {

constexpr int kObs = 3, kAct = 2, kStates = 16;

struct TinyActor {
  nn::MlpShape shape = nn::ActorShape(kObs, kAct, 2.0f, {5});
  std::vector<float> params;
  std::vector<float> states;
  std::vector<nn::LayerOffsets> offsets = nn::ComputeLayerOffsets(shape);

  TinyActor() {
    params.resize(nn::ParamCount(shape));
    Rng rng(7);
    nn::InitPyTorchDefault(shape, rng, params.data());
    // Hidden unit 0 is dead on every state (large negative bias): its weights get zero gradient -> clamp to 1.
    params[offsets[0].bias + 0] = -100.0f;
    // Input 2 is tiny on every state: the first-layer weights from it get |grad| < 0.01 -> clamp to 0.01.
    Rng state_rng(8);
    for (int q = 0; q < kStates; ++q) {
      states.push_back(static_cast<float>(state_rng.Normal()));
      states.push_back(static_cast<float>(state_rng.Normal()));
      states.push_back(static_cast<float>(1e-5 * state_rng.Normal()));
    }
  }
  bool IsWeight(int64_t k) const {
    for (int l = 0; l < shape.num_layers(); ++l) {
      if (k >= offsets[l].weight && k < offsets[l].weight + shape.sizes[l] * shape.sizes[l + 1]) return true;
    }
    return false;
  }
};

// sum_q pi(s_q)_p in double, for the finite differences of eq. 3.
std::vector<double> SummedActions(const TinyActor& a, const std::vector<double>& params) {
  nn::Mlp<double> mlp(a.shape, kStates);
  const std::vector<double> states(a.states.begin(), a.states.end());
  const double* out = mlp.Forward(params.data(), states.data(), kStates, kObs);
  std::vector<double> sums(kAct, 0.0);
  for (int q = 0; q < kStates; ++q) {
    for (int p = 0; p < kAct; ++p) sums[p] += out[q * kAct + p];
  }
  return sums;
}

TEST(Dopm, SensitivityMatchesFiniteDifferencesOfEq3WithClamps) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ASSERT_EQ(static_cast<int64_t>(y.size()), nn::ParamCount(a.shape));
  const std::vector<double> base(a.params.begin(), a.params.end());
  int clamped_to_one = 0, clamped_to_min = 0;
  for (int64_t k = 0; k < static_cast<int64_t>(base.size()); ++k) {
    const double h = 1e-6;
    std::vector<double> plus = base, minus = base;
    plus[k] += h;
    minus[k] -= h;
    const std::vector<double> sp = SummedActions(a, plus), sm = SummedActions(a, minus);
    double sum_sq = 0;
    for (int p = 0; p < kAct; ++p) {
      const double g = (sp[p] - sm[p]) / (2 * h);
      sum_sq += g * g;
    }
    double expected = std::sqrt(sum_sq);
    if (expected < 1e-9) {
      expected = 1.0;
      ++clamped_to_one;
    } else if (expected < 0.01) {
      expected = 0.01;
      ++clamped_to_min;
    }
    EXPECT_NEAR(y[k], expected, 2e-3 * std::max(1.0, expected)) << "parameter " << k;
  }
  EXPECT_GT(clamped_to_one, 0);  // the dead unit
  EXPECT_GT(clamped_to_min, 0);  // the tiny input
}

// A stub fitness: f(theta) = sum_k c_k theta_k over the weights, recording every candidate it is asked about.
struct LinearFitness {
  std::vector<double> c;
  std::vector<std::vector<float>> calls;
  double operator()(const std::vector<float>& theta) {
    calls.push_back(theta);
    double f = 0;
    for (size_t k = 0; k < theta.size(); ++k) f += c[k] * theta[k];
    return f;
  }
};

// The d = x / y of eq. 2 as the operator must draw it: N(0, sigma^2) per weight in flat order, 0 on biases.
std::vector<float> ExpectedPerturbation(const TinyActor& a, const std::vector<float>& y, double sigma, Rng& rng) {
  std::vector<float> d(y.size(), 0.0f);
  for (size_t k = 0; k < y.size(); ++k) {
    if (a.IsWeight(static_cast<int64_t>(k))) d[k] = static_cast<float>(rng.Normal(0.0, sigma) / y[k]);
  }
  return d;
}

TEST(Dopm, CandidatesFollowEqs2To5AndTheBestIsAdopted) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  LinearFitness stub;
  Rng c_rng(3);
  for (size_t k = 0; k < a.params.size(); ++k) stub.c.push_back(c_rng.Normal());
  const double f_before = stub(a.params);
  stub.calls.clear();
  MutationOptions options;
  options.sigma = 0.05;
  Rng rng = Rng::Stream(1, "dopm", 4), replay = Rng::Stream(1, "dopm", 4);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, f_before, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });

  const std::vector<float> d = ExpectedPerturbation(a, y, options.sigma, replay);
  ASSERT_GE(stub.calls.size(), 2u);
  const std::vector<float>& plus = stub.calls[0];
  const std::vector<float>& minus = stub.calls[1];
  double f_plus = 0;
  for (size_t k = 0; k < a.params.size(); ++k) f_plus += stub.c[k] * plus[k];
  const double alpha = std::fabs(f_plus / f_before);
  for (size_t k = 0; k < a.params.size(); ++k) {
    EXPECT_FLOAT_EQ(plus[k], static_cast<float>(a.params[k] + d[k])) << k;            // eq. 2
    EXPECT_FLOAT_EQ(minus[k], static_cast<float>(a.params[k] - alpha * d[k])) << k;   // eq. 4
    if (!a.IsWeight(static_cast<int64_t>(k))) {
      EXPECT_EQ(plus[k], a.params[k]);  // biases untouched
      EXPECT_EQ(minus[k], a.params[k]);
      EXPECT_EQ(result.params[k], a.params[k]);
    }
  }
  ASSERT_FALSE(result.rounds.empty());
  EXPECT_DOUBLE_EQ(result.rounds[0].alpha, alpha);  // eq. 5
  EXPECT_DOUBLE_EQ(result.rounds[0].f_plus, f_plus);
  // A linear f: one of the opposite directions improves on f_before unless alpha is 0, so one round suffices.
  EXPECT_EQ(result.rounds.size(), 1u);
  EXPECT_EQ(stub.calls.size(), 2u);
  const double f_minus = result.rounds[0].f_minus;
  EXPECT_EQ(result.fitness, std::max(f_plus, f_minus));
  EXPECT_EQ(result.winner, f_plus >= f_minus ? MutationWinner::kPlus : MutationWinner::kMinus);
  EXPECT_EQ(result.params, f_plus >= f_minus ? plus : minus);
}

// Scripted fitness values in call order, recording the candidates.
struct ScriptedFitness {
  std::vector<double> values;
  std::vector<std::vector<float>> calls;
  double operator()(const std::vector<float>& theta) {
    calls.push_back(theta);
    return values.at(calls.size() - 1);
  }
};

TEST(Dopm, FailingFirstRoundTriggersExactlyOneSecondRoundAtOnePointFiveSigma) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ScriptedFitness stub{{1.0, 2.0, 10.0, 3.0, 99.0, 99.0}, {}};
  MutationOptions options;
  options.sigma = 0.02;
  Rng rng(5), replay(5);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, 5.0, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });
  ASSERT_EQ(stub.calls.size(), 4u);
  ASSERT_EQ(result.rounds.size(), 2u);
  EXPECT_DOUBLE_EQ(result.rounds[0].sigma, 0.02);
  EXPECT_DOUBLE_EQ(result.rounds[1].sigma, 0.02 * 1.5);  // eq. 6
  EXPECT_DOUBLE_EQ(result.rounds[0].alpha, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(result.rounds[1].alpha, 10.0 / 5.0);
  // The second round uses fresh x at 1.5 sigma from the same stream.
  ExpectedPerturbation(a, y, 0.02, replay);
  const std::vector<float> d2 = ExpectedPerturbation(a, y, 0.03, replay);
  for (size_t k = 0; k < a.params.size(); ++k) {
    EXPECT_FLOAT_EQ(stub.calls[2][k], static_cast<float>(a.params[k] + d2[k]));
    EXPECT_FLOAT_EQ(stub.calls[3][k], static_cast<float>(a.params[k] - 2.0 * d2[k]));
  }
  EXPECT_EQ(result.winner, MutationWinner::kSecondPlus);
  EXPECT_EQ(result.fitness, 10.0);
  EXPECT_EQ(result.params, stub.calls[2]);
}

TEST(Dopm, BothRoundsFailingStopsAfterTwoAndAdoptsTheBestCandidate) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ScriptedFitness stub{{1.0, 4.0, 2.0, 3.0, 99.0}, {}};
  MutationOptions options;
  Rng rng(6);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, 5.0, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });
  EXPECT_EQ(stub.calls.size(), 4u);
  EXPECT_EQ(result.rounds.size(), 2u);
  EXPECT_EQ(result.winner, MutationWinner::kMinus);
  EXPECT_EQ(result.fitness, 4.0);
  EXPECT_EQ(result.params, stub.calls[1]);
}

TEST(Dopm, SuccessfulFirstRoundHasNoSecondRound) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ScriptedFitness stub{{6.0, 1.0, 99.0, 99.0}, {}};
  MutationOptions options;
  Rng rng(7);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, 5.0, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });
  EXPECT_EQ(stub.calls.size(), 2u);
  EXPECT_EQ(result.winner, MutationWinner::kPlus);
  EXPECT_EQ(result.fitness, 6.0);
}

TEST(Dopm, AlphaIsOneWhenFBeforeIsZero) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ScriptedFitness stub{{-3.0, 2.0}, {}};
  MutationOptions options;
  Rng rng(8);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, 0.0, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });
  EXPECT_DOUBLE_EQ(result.rounds[0].alpha, 1.0);
  for (size_t k = 0; k < a.params.size(); ++k) {
    EXPECT_FLOAT_EQ(stub.calls[1][k] - a.params[k], -(stub.calls[0][k] - a.params[k]));
  }
}

TEST(ProximalAblation, IsOneThetaPlusDRound) {
  TinyActor a;
  const std::vector<float> y = Sensitivity(a.shape, a.params.data(), a.states.data(), kStates);
  ScriptedFitness stub{{1.0, 99.0}, {}};
  MutationOptions options;
  options.mutation = config::PROXIMAL;
  Rng rng(9), replay(9);
  const MutationResult result =
      ProximalMutate(a.shape, a.params, y, 5.0, options, rng, [&stub](const std::vector<float>& t) { return stub(t); });
  ASSERT_EQ(stub.calls.size(), 1u);  // even though it failed: no opposite, no second round
  const std::vector<float> d = ExpectedPerturbation(a, y, options.sigma, replay);
  for (size_t k = 0; k < a.params.size(); ++k) {
    EXPECT_FLOAT_EQ(result.params[k], static_cast<float>(a.params[k] + d[k]));
  }
  EXPECT_EQ(result.fitness, 1.0);
  EXPECT_EQ(result.winner, MutationWinner::kPlus);
}

}  // namespace
}  // namespace lcerl::rollout_worker
