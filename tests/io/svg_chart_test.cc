#include "common/io/svg_chart.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/support/xml_check.h"

namespace lcerl::io {
namespace {

using testing_support::XmlElementNames;
using testing_support::XmlProblem;

size_t Count(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

TEST(XmlCheck, CatchesWhatItShould) {
  EXPECT_EQ(XmlProblem("<?xml version=\"1.0\"?>\n<a x=\"1\"><b/>t &amp; u</a>\n"), "");
  EXPECT_NE(XmlProblem("<a><b></a></b>"), "");
  EXPECT_NE(XmlProblem("<a>x & y</a>"), "");
  EXPECT_NE(XmlProblem("<a x=\"<\"/>"), "");
  EXPECT_NE(XmlProblem("<a x=1/>"), "");
  EXPECT_NE(XmlProblem("<a/><b/>"), "");
  EXPECT_NE(XmlProblem("<a>"), "");
}

TEST(SvgChart, EscapeXml) { EXPECT_EQ(EscapeXml("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;"); }

TEST(SvgChart, NiceTicks) {
  EXPECT_EQ(NiceTicks(0, 1e6), (std::vector<double>{0, 2e5, 4e5, 6e5, 8e5, 1e6}));
  EXPECT_EQ(NiceTicks(0, 300000), (std::vector<double>{0, 100000, 200000, 300000}));
  const std::vector<double> t = NiceTicks(-13, 87);
  EXPECT_EQ(t.front(), 0);  // covers whole 20s from the first inside the range
  EXPECT_EQ(t.back(), 80);
}

TEST(SvgChart, WellFormedWithExpectedSeriesBandsAndLegend) {
  LineChart chart;
  chart.title = "Hopper-v4 <test> & \"quotes\"";
  chart.x_label = "counted steps";
  chart.y_label = "return";
  chart.series.push_back({"LCERL (2 seeds)", {0, 5000, 10000}, {10, 500, 1200}, {1, 50, 300}});
  chart.series.push_back({"TD3 <b>", {0, 5000, 10000}, {12, NAN, 900}, {}});
  const std::string svg = RenderSvg(chart);
  ASSERT_EQ(XmlProblem(svg), "") << svg;
  const std::vector<std::string> names = XmlElementNames(svg);
  EXPECT_EQ(names.front(), "svg");
  EXPECT_EQ(std::count(names.begin(), names.end(), "polyline"), 2);  // one line per series
  EXPECT_EQ(std::count(names.begin(), names.end(), "polygon"), 1);   // a band only where given
  EXPECT_EQ(Count(svg, "data-label=\"LCERL (2 seeds)\""), 1u);
  EXPECT_EQ(Count(svg, ">TD3 &lt;b&gt;</text>"), 1u);  // legend, escaped
  EXPECT_NE(svg.find("Hopper-v4 &lt;test&gt; &amp; &quot;quotes&quot;"), std::string::npos);
  EXPECT_NE(svg.find(">counted steps</text>"), std::string::npos);
  EXPECT_NE(svg.find(">10k</text>"), std::string::npos);  // x tick at the budget
  // The band's polygon has 2 points per x; the TD3 line leaves the NaN point out.
  const size_t poly = svg.find("<polygon");
  EXPECT_EQ(Count(svg.substr(poly, svg.find("/>", poly) - poly), ","), 6u);
  const size_t td3 = svg.find("<polyline", svg.find("data-label=\"TD3"));
  EXPECT_EQ(Count(svg.substr(td3, svg.find("/>", td3) - td3), ","), 2u);
}

TEST(SvgChart, PointSeriesDrawMarkersAndIntegerTicks) {
  LineChart chart;
  chart.integer_x = true;
  chart.series.push_back({"line", {0, 1, 2}, {10, 20, 30}, {}});
  chart.series.push_back({"points", {-0.1, -0.1, 0.9, 1.9}, {15, NAN, 25, 5}, {}, SeriesStyle::kPoints});
  const std::string svg = RenderSvg(chart);
  ASSERT_EQ(XmlProblem(svg), "") << svg;
  const std::vector<std::string> names = XmlElementNames(svg);
  EXPECT_EQ(std::count(names.begin(), names.end(), "polyline"), 1);  // the point series has no line
  EXPECT_EQ(Count(svg, "<circle class=\"point\""), 3u);              // the NaN point is left out
  EXPECT_EQ(std::count(names.begin(), names.end(), "circle"), 4);     // and one marker in the legend
  const size_t x_axis = svg.find("<g class=\"x-axis\"");
  const std::string x_ticks = svg.substr(x_axis, svg.find("</g>", x_axis) - x_axis);
  for (const char* tick : {">0</text>", ">1</text>", ">2</text>"}) EXPECT_EQ(Count(x_ticks, tick), 1u) << tick;
  EXPECT_EQ(Count(x_ticks, "<text"), 4u) << "x ticks only at whole numbers (and the axis label)";
}

TEST(SvgChart, BandFloorCutsTheBandButNotTheLine) {
  LineChart chart;
  chart.series.push_back({"loss", {0, 1, 2}, {1, 4, 2}, {3, 1, 5}});  // mean - std reaches -3
  // In pixels (y grows downwards): the band's lowest point, and where the 0 tick is.
  const auto lowest_band_and_zero = [&] {
    const std::string svg = RenderSvg(chart);
    const size_t start = svg.find("points=\"", svg.find("<polygon")) + 8;
    const std::string points = svg.substr(start, svg.find('"', start) - start);
    double lowest = -1;
    for (size_t comma = points.find(','); comma != std::string::npos; comma = points.find(',', comma + 1))
      lowest = std::max(lowest, std::stod(points.substr(comma + 1)));
    const size_t zero_label = svg.find(">0</text>", svg.find("<g class=\"y-axis\""));
    const size_t zero_line = svg.rfind("<line", zero_label);
    return std::pair{lowest, std::stod(svg.substr(svg.find("y1=\"", zero_line) + 4))};
  };
  const auto [unfloored, zero] = lowest_band_and_zero();
  EXPECT_GT(unfloored, zero + 1) << "without a floor the band goes below 0";
  chart.band_floor = 0;
  const auto [floored, zero_again] = lowest_band_and_zero();
  EXPECT_DOUBLE_EQ(floored, zero_again) << "the band ends on the 0 tick";
  // A line below the floor is still drawn there, and its band does not jump above it.
  chart.series[0].y[0] = -1;
  const auto [below, zero_third] = lowest_band_and_zero();
  EXPECT_GT(below, zero_third + 1);
}

TEST(SvgChart, TheLegendIsAsWideAsItsLongestLabel) {
  const auto plot_width = [](const std::string& label) {
    LineChart chart;
    chart.series.push_back({label, {0, 1}, {0, 1}, {}});
    const std::string svg = RenderSvg(chart);
    const size_t frame = svg.find("fill=\"none\" stroke=\"#333333\"");  // the plot's frame
    const size_t width = svg.rfind("width=\"", frame) + 7;
    return std::stod(svg.substr(width, svg.find('"', width) - width));
  };
  const double short_label = plot_width("TD3 (5 seeds)");
  const double long_label = plot_width("lcerl_elite_noise_and_more (5 seeds)");
  EXPECT_LT(long_label, short_label) << "the plot gives way to the legend";
  // 36 characters at 7 px, with the swatch and gaps: the legend's text ends inside the 760 px chart.
  EXPECT_LE(78 + long_label + 16 + 28 + 7 * 36, 760);
  EXPECT_EQ(plot_width("TD3 (5 seeds)"), short_label) << "short labels keep the default margin";
  // Characters, not bytes: 18 "±" are 36 bytes (wider than the default margin if counted as bytes) but 18
  // characters (narrower).
  std::string pluses;
  for (int k = 0; k < 18; ++k) pluses += "±";
  EXPECT_EQ(plot_width(pluses), short_label);
}

TEST(SvgChart, AreasFillBetweenTheirBaseAndTheirTop) {
  LineChart chart;
  chart.series.push_back({"lower", {0, 1, 2}, {1, 2, 1}, {}, SeriesStyle::kArea});
  chart.series.push_back({"upper", {0, 1, 2}, {3, 3, 3}, {}, SeriesStyle::kArea, {1, 2, 1}});
  const std::string svg = RenderSvg(chart);
  ASSERT_EQ(XmlProblem(svg), "") << svg;
  EXPECT_EQ(Count(svg, "<polygon class=\"area\""), 2u);
  EXPECT_EQ(Count(svg, "<polyline"), 0u) << "areas are not lines";
  // Each polygon: its top left to right, then its base right to left (3 + 3 points).
  const size_t second = svg.find("points=\"", svg.find("data-label=\"upper\"")) + 8;
  const std::string points = svg.substr(second, svg.find('"', second) - second);
  EXPECT_EQ(Count(points, ","), 6u);
  // The y axis reaches the lower area's 0 base.
  EXPECT_NE(svg.find(">0</text>", svg.find("<g class=\"y-axis\"")), std::string::npos);
  // The legend shows a filled swatch for each area.
  const size_t legend = svg.find("<g class=\"legend\"");
  EXPECT_EQ(Count(svg.substr(legend), "<rect"), 2u);
}

TEST(SvgChart, EmptyAndFlatChartsStillRender) {
  LineChart empty;
  EXPECT_EQ(XmlProblem(RenderSvg(empty)), "");
  LineChart flat;
  flat.series.push_back({"flat", {0, 1}, {5, 5}, {}});
  const std::string svg = RenderSvg(flat);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::io
