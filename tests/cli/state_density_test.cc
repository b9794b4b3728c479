// The visited-state KDE (the paper's Fig. 10): it peaks where the points are, integrates to one, follows Scott's
// rule, and renders as a well-formed heat map.
#include "deploy/cli/state_density.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/io/svg_chart.h"
#include "common/rng/rng.h"
#include "tests/support/xml_check.h"

namespace lcerl::stats {
namespace {

TEST(StateDensity, PeaksWhereThePointsAreAndIntegratesToOne) {
  // 900 points around (1, 2) with std 0.3, and 100 around (-3, -3) with std 0.3.
  Rng rng(11);
  std::vector<double> xs, ys;
  for (int k = 0; k < 1000; ++k) {
    const bool main_cluster = k < 900;
    xs.push_back((main_cluster ? 1.0 : -3.0) + 0.3 * rng.Normal());
    ys.push_back((main_cluster ? 2.0 : -3.0) + 0.3 * rng.Normal());
  }
  const DensityGrid g = Kde2d(xs, ys, 0.2, 0.2, -5, 4, -5, 5, 90, 100);
  int best = 0;
  for (int i = 1; i < g.nx * g.ny; ++i)
    if (g.density[i] > g.density[best]) best = i;
  EXPECT_NEAR(g.cell_x(best % g.nx), 1.0, 0.2);
  EXPECT_NEAR(g.cell_y(best / g.nx), 2.0, 0.2);
  // The small cluster is a second, lower bump; between them the density is near zero.
  const auto at = [&](double x, double y) {
    return g.at(static_cast<int>((x - g.x_low) / (g.x_high - g.x_low) * g.nx),
                static_cast<int>((y - g.y_low) / (g.y_high - g.y_low) * g.ny));
  };
  EXPECT_GT(at(-3, -3), 20 * at(-1, -0.5));
  EXPECT_LT(at(-3, -3), at(1, 2));
  double integral = 0;
  for (double d : g.density) integral += d * (g.x_high - g.x_low) / g.nx * (g.y_high - g.y_low) / g.ny;
  EXPECT_NEAR(integral, 1.0, 0.02);
  // The peak's height: 0.9 of the points in a 2-D Gaussian of std sqrt(0.3^2 + 0.2^2) in each axis.
  const double s2 = 0.3 * 0.3 + 0.2 * 0.2;
  EXPECT_NEAR(g.density[best], 0.9 / (2 * M_PI * s2), 0.15 * 0.9 / (2 * M_PI * s2));
}

TEST(StateDensity, ABandwidthNarrowerThanACellStillIntegratesToOne) {
  Rng rng(3);
  std::vector<double> xs, ys;
  for (int k = 0; k < 500; ++k) xs.push_back(rng.Uniform(0.2, 0.8)), ys.push_back(rng.Uniform(0.2, 0.8));
  const DensityGrid g = Kde2d(xs, ys, 0.001, 0.001, 0, 1, 0, 1, 20, 20);  // cells 0.05 wide, 50 bandwidths
  double integral = 0;
  for (double d : g.density) integral += d * 0.05 * 0.05;
  EXPECT_NEAR(integral, 1.0, 1e-9);
}

TEST(StateDensity, ScottsRuleAndRange) {
  std::vector<double> v;
  for (int k = 0; k < 64; ++k) v.push_back(k % 2 == 0 ? 1.0 : -1.0);  // std ~ 1.008, n = 64: n^(-1/6) = 0.5
  EXPECT_NEAR(ScottBandwidth(v), std::sqrt(64.0 / 63) * 0.5, 1e-12);
  double lo = 0, hi = 0;
  DensityRange(v, 0.5, &lo, &hi);
  EXPECT_DOUBLE_EQ(lo, -2.5);
  EXPECT_DOUBLE_EQ(hi, 2.5);
  EXPECT_GT(ScottBandwidth({3.0, 3.0, 3.0}), 0) << "a flat set still gets a bandwidth";
}

TEST(StateDensity, HeatMapIsWellFormedWithOneCellPerVisibleValue) {
  io::HeatMap map;
  map.title = "Hopper-v4, lcerl: visited states (obs 0 vs obs 1)";
  map.x_label = "obs 0";
  map.y_label = "obs 1";
  map.value_label = "density";
  map.nx = 4, map.ny = 3;
  map.values = {0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 0.005, 4};  // 3 cells at or above 1 % of the highest
  const std::string svg = io::RenderHeatMapSvg(map);
  ASSERT_EQ(testing_support::XmlProblem(svg), "") << svg;
  const size_t cells = svg.find("<g class=\"cells\"");
  const std::string cell_group = svg.substr(cells, svg.find("</g>", cells) - cells);
  size_t rects = 0;
  for (size_t at = cell_group.find("<rect"); at != std::string::npos; at = cell_group.find("<rect", at + 1)) ++rects;
  EXPECT_EQ(rects, 3u);
  EXPECT_NE(svg.find("#fde725"), std::string::npos) << "the highest value is the ramp's top colour";
  EXPECT_NE(svg.find(">density</text>"), std::string::npos);
  EXPECT_NE(svg.find(">obs 1</text>"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::stats
