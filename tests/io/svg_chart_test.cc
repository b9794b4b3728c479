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
