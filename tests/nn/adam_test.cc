#include "common/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/nn/polyak.h"

namespace lcerl::nn {
namespace {

TEST(AdamTest, MatchesHandComputedSteps) {
  // Two parameters, three steps with fixed gradients; expected values written out from torch.optim.Adam's update.
  const AdamOptions o{.lr = 0.1, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8};
  Adam adam(2, o);
  float p[2] = {1.0f, -2.0f};
  const float grads[3][2] = {{0.5f, -1.0f}, {0.25f, 2.0f}, {-1.0f, 0.0f}};
  double m[2] = {0, 0}, v[2] = {0, 0}, expected[2] = {1.0, -2.0};
  for (int t = 1; t <= 3; ++t) {
    adam.Step(p, grads[t - 1]);
    for (int k = 0; k < 2; ++k) {
      const double g = grads[t - 1][k];
      m[k] = 0.9 * m[k] + 0.1 * g;
      v[k] = 0.999 * v[k] + 0.001 * g * g;
      const double step = 0.1 / (1 - std::pow(0.9, t));
      expected[k] -= step * m[k] / (std::sqrt(v[k]) / std::sqrt(1 - std::pow(0.999, t)) + 1e-8);
      EXPECT_NEAR(p[k], expected[k], 1e-6) << "step " << t << " param " << k;
    }
  }
  // Step 1 of Adam moves every parameter by lr against the sign of its gradient.
  Adam fresh(2, o);
  float q[2] = {0.0f, 0.0f};
  fresh.Step(q, grads[0]);
  EXPECT_NEAR(q[0], -0.1f, 1e-6);
  EXPECT_NEAR(q[1], 0.1f, 1e-6);
  // Reset forgets the moments and the step count.
  fresh.Reset();
  EXPECT_EQ(fresh.steps(), 0);
  EXPECT_EQ(fresh.first_moment()[0], 0.0f);
}

TEST(PolyakTest, SoftUpdate) {
  const float online[3] = {1.0f, 2.0f, -4.0f};
  float target[3] = {0.0f, 2.0f, 4.0f};
  SoftUpdate(online, target, 3, 0.25f);
  EXPECT_FLOAT_EQ(target[0], 0.25f);
  EXPECT_FLOAT_EQ(target[1], 2.0f);
  EXPECT_FLOAT_EQ(target[2], 2.0f);
}

}  // namespace
}  // namespace lcerl::nn
