#include "common/io/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lcerl::io {
namespace {

// Colour-blind-safe palette (Okabe-Ito), cycled.
constexpr const char* kColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                   "#E69F00", "#56B4E9", "#000000", "#F0E442"};
constexpr int kLeft = 78, kRight = 190, kTop = 44, kBottom = 58;  // margins in pixels; the legend is on the right
constexpr double kLegendCharWidth = 7.0;  // pixels per character of a 12 px sans-serif label, a little generous
constexpr double kMarkerRadius = 2.6;                              // pixels, of kPoints series

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// Ticks as people write them on learning curves: 250k, 1M, 0.5, 1200.
std::string TickLabel(double v, double step, double largest) {
  double scale = 1;
  const char* suffix = "";
  if (largest >= 1e6) scale = 1e6, suffix = "M";
  else if (largest >= 1e4) scale = 1e3, suffix = "k";
  const double scaled_step = step / scale;
  const int decimals = scaled_step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(scaled_step) - 1e-9));
  char buf[64];
  double shown = v / scale;
  if (std::fabs(shown) < scaled_step * 1e-9) return "0";  // not "-0" or "0.0M"
  std::snprintf(buf, sizeof(buf), "%.*f%s", decimals, shown, suffix);
  return buf;
}

// Characters, not bytes, of UTF-8 text (a legend's "±", "π").
size_t CharCount(const std::string& text) {
  return std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Empty or zero-width ranges still get an axis.
  void Settle() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (lo == hi) lo -= 0.5 * std::max(1.0, std::fabs(lo)), hi += 0.5 * std::max(1.0, std::fabs(hi));
  }
};

// One axis: its range in data units, its ticks (step apart) and its name.
struct Axis {
  double lo, hi;
  std::vector<double> ticks;
  double step;
  std::string label;
};

// The document's opening: the <svg> element, a white background and the title centred over the plot.
std::string SvgOpening(int width, int height, const std::string& title, double title_x) {
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Fmt("%.1f", title_x) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" +
         EscapeXml(title) + "</text>\n";
  return svg;
}

// Tick marks, tick labels and the names of both axes around a plot of pw x ph pixels at (kLeft, kTop), in a
// chart `height` pixels high. Ticks outside an axis's range are left out.
std::string AxesSvg(const Axis& x, const Axis& y, double pw, double ph, int height) {
  auto px = [&](double v) { return kLeft + (v - x.lo) / (x.hi - x.lo) * pw; };
  auto py = [&](double v) { return kTop + (y.hi - v) / (y.hi - y.lo) * ph; };
  std::string svg = "<g class=\"x-axis\" text-anchor=\"middle\">\n";
  for (double t : x.ticks) {
    if (t < x.lo - x.step * 1e-9 || t > x.hi + x.step * 1e-9) continue;
    const std::string at = Fmt("%.2f", px(t)), y0 = Fmt("%.2f", kTop + ph);
    svg += "<line x1=\"" + at + "\" y1=\"" + y0 + "\" x2=\"" + at + "\" y2=\"" + Fmt("%.2f", kTop + ph + 5) +
           "\" stroke=\"#333333\"/>";
    svg += "<text x=\"" + at + "\" y=\"" + Fmt("%.2f", kTop + ph + 19) + "\">" +
           EscapeXml(TickLabel(t, x.step, std::max(std::fabs(x.lo), std::fabs(x.hi)))) + "</text>\n";
  }
  svg += "<text x=\"" + Fmt("%.1f", kLeft + pw / 2) + "\" y=\"" + Fmt("%.1f", height - 14.0) + "\">" +
         EscapeXml(x.label) + "</text>\n</g>\n";
  svg += "<g class=\"y-axis\" text-anchor=\"end\">\n";
  for (double t : y.ticks) {
    if (t < y.lo - y.step * 1e-9 || t > y.hi + y.step * 1e-9) continue;
    const std::string at = Fmt("%.2f", py(t));
    svg += "<line x1=\"" + Fmt("%.2f", kLeft - 5.0) + "\" y1=\"" + at + "\" x2=\"" + std::to_string(kLeft) +
           "\" y2=\"" + at + "\" stroke=\"#333333\"/>";
    svg += "<text x=\"" + Fmt("%.2f", kLeft - 8.0) + "\" y=\"" + Fmt("%.2f", py(t) + 4) + "\">" +
           EscapeXml(TickLabel(t, y.step, std::max(std::fabs(y.lo), std::fabs(y.hi)))) + "</text>\n";
  }
  const std::string ymid = Fmt("%.1f", kTop + ph / 2);
  svg += "<text x=\"18\" y=\"" + ymid + "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " + ymid + ")\">" +
         EscapeXml(y.label) + "</text>\n</g>\n";
  return svg;
}

}  // namespace

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || target < 1) return {lo};
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::floor(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push_back(t);
  if (ticks.front() < lo - step * 1e-9) ticks.erase(ticks.begin());
  return ticks;
}

std::string RenderSvg(const LineChart& chart) {
  Range xr, yr;
  for (const ChartSeries& s : chart.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xr.Add(s.x[i]);
      const double b = i < s.band.size() && std::isfinite(s.band[i]) ? std::fabs(s.band[i]) : 0;
      yr.Add(std::max(s.y[i] - b, std::min(s.y[i], chart.band_floor)));
      yr.Add(s.y[i] + b);
      if (s.style == SeriesStyle::kArea) yr.Add(i < s.base.size() ? s.base[i] : 0.0);
    }
  xr.Settle();
  yr.Settle();
  // The y axis extends to whole ticks so the band is never clipped; the x axis keeps the data's range (steps
  // start at 0 and end at the budget).
  std::vector<double> yticks = NiceTicks(yr.lo, yr.hi);
  const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : 1;
  yr.lo = std::min(yr.lo, std::floor(yr.lo / ystep) * ystep);
  yr.hi = std::max(yr.hi, std::ceil(yr.hi / ystep) * ystep);
  yticks = NiceTicks(yr.lo, yr.hi);
  std::vector<double> xticks = NiceTicks(xr.lo, xr.hi);
  if (chart.integer_x && (xticks.size() < 2 || xticks[1] - xticks[0] < 1)) {
    xticks.clear();
    for (double t = std::ceil(xr.lo); t <= xr.hi; ++t) xticks.push_back(t);
  }
  const double xstep = xticks.size() > 1 ? xticks[1] - xticks[0] : 1;

  // The legend's margin fits its longest label, up to 45 % of the width (longer labels run off the edge).
  size_t longest = 0;
  for (const ChartSeries& s : chart.series) longest = std::max(longest, CharCount(s.label));
  const double right = std::min(std::max(16 + 28 + kLegendCharWidth * longest + 8, double(kRight)),
                                std::max(double(kRight), 0.45 * chart.width));
  const double pw = chart.width - kLeft - right, ph = chart.height - kTop - kBottom;
  auto px = [&](double x) { return kLeft + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto py = [&](double y) { return kTop + (yr.hi - y) / (yr.hi - yr.lo) * ph; };
  auto point = [&](double x, double y) { return Fmt("%.2f", px(x)) + "," + Fmt("%.2f", py(y)) + " "; };

  std::string svg = SvgOpening(chart.width, chart.height, chart.title, kLeft + pw / 2);

  svg += "<g class=\"grid\" stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double t : yticks)
    svg += "<line x1=\"" + Fmt("%.2f", px(xr.lo)) + "\" y1=\"" + Fmt("%.2f", py(t)) + "\" x2=\"" +
           Fmt("%.2f", px(xr.hi)) + "\" y2=\"" + Fmt("%.2f", py(t)) + "\"/>\n";
  svg += "</g>\n";
  svg += "<rect x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" +
         Fmt("%.2f", pw) + "\" height=\"" + Fmt("%.2f", ph) + "\" fill=\"none\" stroke=\"#333333\"/>\n";

  svg += AxesSvg({xr.lo, xr.hi, xticks, xstep, chart.x_label}, {yr.lo, yr.hi, yticks, ystep, chart.y_label}, pw, ph,
                 chart.height);

  for (size_t k = 0; k < chart.series.size(); ++k) {
    const ChartSeries& s = chart.series[k];
    const char* color = kColors[k % (sizeof(kColors) / sizeof(kColors[0]))];
    std::string line, upper, lower;
    std::vector<std::string> lower_points;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      line += point(s.x[i], s.y[i]);
      if (i < s.band.size()) {
        const double b = std::isfinite(s.band[i]) ? std::fabs(s.band[i]) : 0;
        upper += point(s.x[i], s.y[i] + b);
        lower_points.push_back(point(s.x[i], std::max(s.y[i] - b, std::min(s.y[i], chart.band_floor))));
      }
    }
    for (auto it = lower_points.rbegin(); it != lower_points.rend(); ++it) lower += *it;
    svg += "<g class=\"series\" data-label=\"" + EscapeXml(s.label) + "\">\n";
    if (!upper.empty())
      svg += "<polygon class=\"band\" points=\"" + upper + lower + "\" fill=\"" + color +
             "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n";
    if (s.style == SeriesStyle::kArea) {
      std::string top, bottom;
      std::vector<std::string> bottom_points;
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        top += point(s.x[i], s.y[i]);
        bottom_points.push_back(point(s.x[i], i < s.base.size() && std::isfinite(s.base[i]) ? s.base[i] : 0.0));
      }
      for (auto it = bottom_points.rbegin(); it != bottom_points.rend(); ++it) bottom += *it;
      if (!top.empty())
        svg += "<polygon class=\"area\" points=\"" + top + bottom + "\" fill=\"" + color +
               "\" fill-opacity=\"0.75\" stroke=\"" + color + "\" stroke-width=\"0.8\"/>\n";
    } else if (s.style == SeriesStyle::kPoints) {
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        svg += "<circle class=\"point\" cx=\"" + Fmt("%.2f", px(s.x[i])) + "\" cy=\"" + Fmt("%.2f", py(s.y[i])) +
               "\" r=\"" + Fmt("%.1f", kMarkerRadius) + "\" fill=\"" + color + "\" fill-opacity=\"0.7\"/>\n";
      }
    } else if (!line.empty()) {
      svg += "<polyline class=\"line\" points=\"" + line + "\" fill=\"none\" stroke=\"" + color +
             "\" stroke-width=\"1.8\" stroke-linejoin=\"round\"/>\n";
    }
    svg += "</g>\n";
  }

  svg += "<g class=\"legend\">\n";
  const double lx = kLeft + pw + 16;
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const char* color = kColors[k % (sizeof(kColors) / sizeof(kColors[0]))];
    const double ly = kTop + 10 + 20.0 * k;
    if (chart.series[k].style == SeriesStyle::kArea)
      svg += "<rect x=\"" + Fmt("%.1f", lx) + "\" y=\"" + Fmt("%.1f", ly - 6) + "\" width=\"22\" height=\"12\" fill=\"" +
             color + "\" fill-opacity=\"0.75\"/>";
    else if (chart.series[k].style == SeriesStyle::kPoints)
      svg += "<circle cx=\"" + Fmt("%.1f", lx + 11) + "\" cy=\"" + Fmt("%.1f", ly) + "\" r=\"" +
             Fmt("%.1f", kMarkerRadius + 1) + "\" fill=\"" + color + "\"/>";
    else
      svg += "<line x1=\"" + Fmt("%.1f", lx) + "\" y1=\"" + Fmt("%.1f", ly) + "\" x2=\"" + Fmt("%.1f", lx + 22) +
             "\" y2=\"" + Fmt("%.1f", ly) + "\" stroke=\"" + color + "\" stroke-width=\"3\"/>";
    svg += "<text x=\"" + Fmt("%.1f", lx + 28) + "\" y=\"" + Fmt("%.1f", ly + 4) + "\">" + EscapeXml(chart.series[k].label) +
           "</text>\n";
  }
  svg += "</g>\n</svg>\n";
  return svg;
}

namespace {

// Five stops of matplotlib's viridis, interpolated linearly: t in [0, 1].
std::string RampColour(double t) {
  static const double kStops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  char buf[16];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", static_cast<int>(std::lround(kStops[k][0] + f * (kStops[k + 1][0] - kStops[k][0]))),
                static_cast<int>(std::lround(kStops[k][1] + f * (kStops[k + 1][1] - kStops[k][1]))),
                static_cast<int>(std::lround(kStops[k][2] + f * (kStops[k + 1][2] - kStops[k][2]))));
  return buf;
}

}  // namespace

std::string RenderHeatMapSvg(const HeatMap& map) {
  constexpr double kBarWidth = 16, kBarGap = 18, kBarLabels = 70;
  const double pw = map.width - kLeft - kBarGap - kBarWidth - kBarLabels, ph = map.height - kTop - kBottom;
  double highest = 0, lowest = 0;
  bool any = false;
  for (double v : map.values)
    if (std::isfinite(v)) {
      highest = any ? std::max(highest, v) : v, lowest = any ? std::min(lowest, v) : v;
      any = true;
    }
  const double span = highest > lowest ? highest - lowest : 1;
  const double xr = map.x_high > map.x_low ? map.x_high - map.x_low : 1;
  const double yr = map.y_high > map.y_low ? map.y_high - map.y_low : 1;
  std::string svg = SvgOpening(map.width, map.height, map.title, kLeft + pw / 2);
  svg += "<rect x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" + Fmt("%.2f", pw) +
         "\" height=\"" + Fmt("%.2f", ph) + "\" fill=\"" + RampColour(0) + "\"/>\n";
  svg += "<g class=\"cells\" shape-rendering=\"crispEdges\">\n";
  const double cw = pw / std::max(1, map.nx), chh = ph / std::max(1, map.ny);
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix) {
      const size_t i = static_cast<size_t>(iy) * map.nx + ix;
      if (i >= map.values.size() || !std::isfinite(map.values[i])) continue;
      const double t = (map.values[i] - lowest) / span;
      if (t < 0.01) continue;
      // Cells overlap by a hair so no background shows between them.
      svg += "<rect x=\"" + Fmt("%.2f", kLeft + ix * cw) + "\" y=\"" + Fmt("%.2f", kTop + (map.ny - 1 - iy) * chh) +
             "\" width=\"" + Fmt("%.2f", cw + 0.3) + "\" height=\"" + Fmt("%.2f", chh + 0.3) + "\" fill=\"" +
             RampColour(t) + "\"/>\n";
    }
  svg += "</g>\n";
  svg += "<rect x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" + Fmt("%.2f", pw) +
         "\" height=\"" + Fmt("%.2f", ph) + "\" fill=\"none\" stroke=\"#333333\"/>\n";

  const std::vector<double> xticks = NiceTicks(map.x_low, map.x_high), yticks = NiceTicks(map.y_low, map.y_high);
  svg += AxesSvg({map.x_low, map.x_low + xr, xticks, xticks.size() > 1 ? xticks[1] - xticks[0] : 1, map.x_label},
                 {map.y_low, map.y_low + yr, yticks, yticks.size() > 1 ? yticks[1] - yticks[0] : 1, map.y_label},
                 pw, ph, map.height);

  // The colour bar: the ramp bottom (lowest) to top (highest), with both values and the name.
  const double bx = kLeft + pw + kBarGap;
  svg += "<g class=\"colour-bar\">\n";
  constexpr int kSteps = 32;
  for (int k = 0; k < kSteps; ++k)
    svg += "<rect x=\"" + Fmt("%.2f", bx) + "\" y=\"" + Fmt("%.2f", kTop + ph * (kSteps - 1 - k) / kSteps) +
           "\" width=\"" + Fmt("%.1f", kBarWidth) + "\" height=\"" + Fmt("%.2f", ph / kSteps + 0.3) + "\" fill=\"" +
           RampColour((k + 0.5) / kSteps) + "\"/>\n";
  svg += "<text x=\"" + Fmt("%.2f", bx + kBarWidth + 4) + "\" y=\"" + Fmt("%.2f", kTop + 10.0) + "\">" +
         EscapeXml(Fmt("%.3g", highest)) + "</text>\n";
  svg += "<text x=\"" + Fmt("%.2f", bx + kBarWidth + 4) + "\" y=\"" + Fmt("%.2f", kTop + ph) + "\">" +
         EscapeXml(Fmt("%.3g", lowest)) + "</text>\n";
  const std::string bmid = Fmt("%.1f", kTop + ph / 2);
  const std::string bxl = Fmt("%.1f", bx + kBarWidth + 14);
  svg += "<text x=\"" + bxl + "\" y=\"" + bmid + "\" text-anchor=\"middle\" transform=\"rotate(-90 " + bxl + " " +
         bmid + ")\">" + EscapeXml(map.value_label) + "</text>\n</g>\n</svg>\n";
  return svg;
}

}  // namespace lcerl::io
