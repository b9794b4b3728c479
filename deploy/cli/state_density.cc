#include "deploy/cli/state_density.h"

#include <algorithm>
#include <cmath>

#include "deploy/cli/statistics.h"

namespace lcerl::stats {
namespace {

std::vector<double> Finite(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values)
    if (std::isfinite(v)) out.push_back(v);
  return out;
}

// The Gaussian kernel's weights at whole-cell offsets -r..r, for a bandwidth of `cells` cells, summing to 1: so a
// point's mass is one whatever the bandwidth, also when it is narrower than a cell (the continuous kernel's
// 1 / (sqrt(2 pi) h) would then overstate a cell's share).
std::vector<double> KernelWeights(double cells) {
  const int radius = static_cast<int>(std::ceil(4 * cells));
  std::vector<double> w(2 * radius + 1);
  double sum = 0;
  for (int d = -radius; d <= radius; ++d) sum += w[d + radius] = std::exp(-0.5 * (d / cells) * (d / cells));
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

double ScottBandwidth(const std::vector<double>& values) {
  const std::vector<double> v = Finite(values);
  if (v.size() < 2) return 0.01;
  const double sigma = SampleStd(v);
  if (!(sigma > 0)) return std::max(0.01, 0.01 * std::fabs(Mean(v)));
  return sigma * std::pow(static_cast<double>(v.size()), -1.0 / 6);
}

void DensityRange(const std::vector<double>& values, double bandwidth, double* low, double* high) {
  const std::vector<double> v = Finite(values);
  if (v.empty()) return *low = 0, *high = 1, void();
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  *low = *lo - 3 * bandwidth, *high = *hi + 3 * bandwidth;
  if (!(*high > *low)) *low -= 0.5, *high += 0.5;
}

DensityGrid Kde2d(const std::vector<double>& xs, const std::vector<double>& ys, double bandwidth_x,
                  double bandwidth_y, double x_low, double x_high, double y_low, double y_high, int nx, int ny) {
  DensityGrid g;
  g.x_low = x_low, g.x_high = x_high, g.y_low = y_low, g.y_high = y_high, g.nx = nx, g.ny = ny;
  g.bandwidth_x = bandwidth_x, g.bandwidth_y = bandwidth_y;
  g.density.assign(static_cast<size_t>(nx) * ny, 0.0);
  const double cw = (x_high - x_low) / nx, ch = (y_high - y_low) / ny;
  std::vector<double> bins(g.density.size(), 0.0);
  size_t n = 0;
  for (size_t k = 0; k < xs.size() && k < ys.size(); ++k) {
    if (!std::isfinite(xs[k]) || !std::isfinite(ys[k])) continue;
    ++n;
    const int ix = static_cast<int>(std::floor((xs[k] - x_low) / cw)), iy = static_cast<int>(std::floor((ys[k] - y_low) / ch));
    if (ix >= 0 && ix < nx && iy >= 0 && iy < ny) bins[static_cast<size_t>(iy) * nx + ix] += 1;
  }
  if (n == 0) return g;
  // Separable smoothing, along x and then along y: the same sum of kernels as over the points, in O(cells x width)
  // instead of O(points x cells).
  const std::vector<double> kx = KernelWeights(bandwidth_x / cw), ky = KernelWeights(bandwidth_y / ch);
  const int rx = static_cast<int>(kx.size() / 2), ry = static_cast<int>(ky.size() / 2);
  std::vector<double> along_x(bins.size(), 0.0);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double b = bins[static_cast<size_t>(iy) * nx + ix];
      if (b == 0) continue;
      for (int d = -rx; d <= rx; ++d)
        if (ix + d >= 0 && ix + d < nx) along_x[static_cast<size_t>(iy) * nx + ix + d] += b * kx[d + rx];
    }
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double b = along_x[static_cast<size_t>(iy) * nx + ix];
      if (b == 0) continue;
      for (int d = -ry; d <= ry; ++d)
        if (iy + d >= 0 && iy + d < ny) g.density[static_cast<size_t>(iy + d) * nx + ix] += b * ky[d + ry];
    }
  // Each point spread a mass of one over the cells: a density is mass over the cell's area.
  const double norm = 1.0 / (static_cast<double>(n) * cw * ch);
  for (double& d : g.density) d *= norm;
  return g;
}

}  // namespace lcerl::stats
