// A 2-D kernel density estimate of visited states (the paper's Fig. 10): the density of points (x, y) on a
// regular grid, with a Gaussian kernel whose bandwidth per axis is Scott's rule, h = sigma * n^(-1/6) (scipy's
// gaussian_kde default for two dimensions, with a diagonal covariance). Points are binned onto the grid first and
// the bins smoothed with the separable kernel, which is the exact KDE of the bin centres: fast for the 10^4-10^5
// states of a few evaluations. Pure functions; thread-safe.
#pragma once

#include <cstddef>
#include <vector>

namespace lcerl::stats {

struct DensityGrid {
  double x_low = 0, x_high = 1, y_low = 0, y_high = 1;  // the grid covers [x_low, x_high] x [y_low, y_high]
  int nx = 0, ny = 0;
  std::vector<double> density;  // [ny][nx] row-major, row 0 at y_low; integrates to about 1 over the grid
  double bandwidth_x = 0, bandwidth_y = 0;
  double at(int ix, int iy) const { return density[static_cast<size_t>(iy) * nx + ix]; }
  double cell_x(int ix) const { return x_low + (ix + 0.5) * (x_high - x_low) / nx; }  // the cell's centre
  double cell_y(int iy) const { return y_low + (iy + 0.5) * (y_high - y_low) / ny; }
};

// The range a set of values needs: [min, max] widened by 3 bandwidths each side, so the density falls off inside.
// Non-finite values are left out; a flat set gets a unit-wide range.
void DensityRange(const std::vector<double>& values, double bandwidth, double* low, double* high);

// Scott's bandwidth for n values with sample std sigma (a flat set: 1 % of |mean|, or 0.01).
double ScottBandwidth(const std::vector<double>& values);

// The KDE of the points (xs[k], ys[k]) on an nx x ny grid over the given ranges (points outside are left out of
// the grid but count in n), with the given bandwidths. Non-finite points are left out.
DensityGrid Kde2d(const std::vector<double>& xs, const std::vector<double>& ys, double bandwidth_x,
                  double bandwidth_y, double x_low, double x_high, double y_low, double y_high, int nx, int ny);

}  // namespace lcerl::stats
