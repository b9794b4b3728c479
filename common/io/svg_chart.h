// Charts as standalone SVG (viewable in any browser, no Python): one line (or one set of point markers, a scatter)
// per series, an optional shaded band (y - band, y + band) around each, e.g. mean +- std over seeds; axes with
// "nice" ticks and labels; a title and a legend on the right, as wide as its longest label needs. Points with a non-finite x or y are left out (empty CSV cells
// read as NaN).
// Output is well-formed XML; every text is escaped. Pure functions; safe to call from any thread.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace lcerl::io {

enum class SeriesStyle {
  kLine,    // a polyline through the points in order
  kPoints,  // a marker at each point, unconnected (many values at one x, e.g. the children of a generation)
  kArea,    // the area between base and y filled (stack areas by giving each the one below's y as its base)
};

struct ChartSeries {
  std::string label;         // legend text
  std::vector<double> x;     // same length as y
  std::vector<double> y;
  std::vector<double> band;  // half-width around y at each point; empty = no band
  SeriesStyle style = SeriesStyle::kLine;
  std::vector<double> base = {};  // kArea: the area's lower edge at each point; empty = 0
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<ChartSeries> series;
  int width = 760;  // pixels, legend included
  int height = 460;
  bool integer_x = false;  // x ticks at whole numbers only (x counts something, e.g. generations)
  // Bands are cut at this lower edge: 0 for a quantity no value of which is negative (a loss), whose mean - std
  // can be. Lines and points are not cut.
  double band_floor = -std::numeric_limits<double>::infinity();
};

std::string RenderSvg(const LineChart& chart);

// A heat map of values on a regular grid (e.g. a density of visited states): one cell per value, coloured on a
// viridis-like ramp from the lowest (dark blue) to the highest value (yellow), with a colour bar naming both.
// Cells in the lowest 1 % of the range are left as the background (the ramp's lowest colour), which keeps the
// file small for a concentrated density. Each map has its own colour scale (its bar names both ends).
struct HeatMap {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string value_label;  // the colour bar's name, e.g. "density"
  double x_low = 0, x_high = 1, y_low = 0, y_high = 1;
  int nx = 0, ny = 0;
  std::vector<double> values;  // [ny][nx] row-major, row 0 at y_low (drawn at the bottom)
  int width = 600;
  int height = 480;
};
std::string RenderHeatMapSvg(const HeatMap& map);

// Text with &, <, >, " and ' replaced by entities: safe in XML content and attribute values.
std::string EscapeXml(std::string_view text);

// About `target` evenly spaced round values (steps of 1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target = 5);

}  // namespace lcerl::io
