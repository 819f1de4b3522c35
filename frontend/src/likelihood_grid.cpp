// SPDX-License-Identifier: MIT
#include "slam2d/frontend/likelihood_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam2d/core/error.h"

namespace slam2d {
namespace {

void CheckOptions(const LikelihoodGridOptions& o) {
  if (!(o.resolution > 0.0) || !(o.sigma > 0.0) || !(o.cutoff_sigmas > 0.0) || o.levels < 1 ||
      o.levels > 12 || !std::isfinite(o.resolution) || !std::isfinite(o.sigma)) {
    throw Error("BuildLikelihoodGrid: invalid options");
  }
}

/// Origin and size of a grid that holds every target point with `radius` cells around it.
/// Low-side padding of 2^(levels-1) empty cells: a coarse window that starts left of the grid
/// then covers only empty cells, so At() returning 0 outside stays an upper bound.
void PlaceGrid(const PointCloud2& target, const LikelihoodGridOptions& o, int radius,
               LikelihoodGrid& grid) {
  Eigen::Vector2d lo = target.front(), hi = target.front();
  for (const Eigen::Vector2d& p : target) {
    if (!p.allFinite()) throw Error("BuildLikelihoodGrid: non-finite target point");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if ((hi - lo).maxCoeff() > o.max_extent)
    throw Error("BuildLikelihoodGrid: target extent exceeds max_extent");
  const int pad = (1 << (o.levels - 1)) + radius;
  grid.origin = lo - Eigen::Vector2d::Constant(pad * o.resolution);
  grid.width = static_cast<int>(std::ceil((hi.x() - grid.origin.x()) / o.resolution)) + radius + 1;
  grid.height = static_cast<int>(std::ceil((hi.y() - grid.origin.y()) / o.resolution)) + radius + 1;
}

/// Per cell, the smallest squared distance from its centre to a target point within `radius`
/// cells (infinity where there is none).
std::vector<double> NearestSquaredDistances(const PointCloud2& target, const LikelihoodGrid& grid,
                                            int radius) {
  const auto w = static_cast<std::size_t>(grid.width);
  std::vector<double> nearest_sq(w * static_cast<std::size_t>(grid.height),
                                 std::numeric_limits<double>::infinity());
  std::vector<double> dx_sq(static_cast<std::size_t>(2 * radius + 1));
  const double res = grid.resolution;
  for (const Eigen::Vector2d& p : target) {
    const int cx = static_cast<int>(std::floor((p.x() - grid.origin.x()) / res));
    const int cy = static_cast<int>(std::floor((p.y() - grid.origin.y()) / res));
    const int x0 = std::max(0, cx - radius), x1 = std::min(grid.width - 1, cx + radius);
    const int y0 = std::max(0, cy - radius), y1 = std::min(grid.height - 1, cy + radius);
    for (int x = x0; x <= x1; ++x) {
      const double dx = grid.origin.x() + (x + 0.5) * res - p.x();
      dx_sq[static_cast<std::size_t>(x - x0)] = dx * dx;
    }
    for (int y = y0; y <= y1; ++y) {
      const double dy = grid.origin.y() + (y + 0.5) * res - p.y();
      const double dy_sq = dy * dy;
      double* row =
          nearest_sq.data() + static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x0);
      for (int i = 0; i <= x1 - x0; ++i)
        row[i] = std::min(row[i], dx_sq[static_cast<std::size_t>(i)] + dy_sq);
    }
  }
  return nearest_sq;
}

/// The fine level: each cell takes the value of its nearest point within the cutoff. The
/// value falls with the distance, so the largest of the points' values is the value of the
/// smallest squared distance: one exp per reached cell.
std::vector<std::uint8_t> FineLevel(const std::vector<double>& nearest_sq, double cutoff,
                                    double sigma) {
  const double inv_two_sigma_sq = 1.0 / (2.0 * sigma * sigma);
  const double cutoff_sq = cutoff * cutoff;
  std::vector<std::uint8_t> fine(nearest_sq.size(), 0);
  for (std::size_t i = 0; i < nearest_sq.size(); ++i) {
    const double d_sq = nearest_sq[i];
    if (d_sq <= cutoff_sq)
      fine[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::exp(-d_sq * inv_two_sigma_sq)));
  }
  return fine;
}

/// Level h from level h-1 (`prev`, s = 2^(h-1)): the maximum over the 2^h x 2^h fine cells
/// from (x, y) = the maximum of `prev` at (x, y), (x+s, y), (x, y+s), (x+s, y+s), cells beyond
/// the grid 0; taken as a maximum along the rows (into `rows`), then along the columns.
std::vector<std::uint8_t> CoarserLevel(const std::vector<std::uint8_t>& prev, std::size_t w,
                                       std::size_t height, std::size_t s,
                                       std::vector<std::uint8_t>& rows) {
  for (std::size_t y = 0; y < height; ++y) {
    const std::uint8_t* in = prev.data() + y * w;
    std::uint8_t* out = rows.data() + y * w;
    const std::size_t split = w > s ? w - s : 0;
    for (std::size_t x = 0; x < split; ++x) out[x] = std::max(in[x], in[x + s]);
    for (std::size_t x = split; x < w; ++x) out[x] = in[x];
  }
  std::vector<std::uint8_t> next(prev.size());
  const std::size_t split = height > s ? height - s : 0;
  for (std::size_t y = 0; y < split; ++y) {
    const std::uint8_t* a = rows.data() + y * w;
    const std::uint8_t* b = a + s * w;
    std::uint8_t* out = next.data() + y * w;
    for (std::size_t x = 0; x < w; ++x) out[x] = std::max(a[x], b[x]);
  }
  std::copy(rows.begin() + static_cast<std::ptrdiff_t>(split * w), rows.end(),
            next.begin() + static_cast<std::ptrdiff_t>(split * w));
  return next;
}

}  // namespace

LikelihoodGrid BuildLikelihoodGrid(const PointCloud2& target, const LikelihoodGridOptions& o) {
  CheckOptions(o);
  LikelihoodGrid grid;
  grid.resolution = o.resolution;
  grid.sigma = o.sigma;
  if (target.empty()) return grid;
  const double cutoff = o.cutoff_sigmas * o.sigma;
  const int radius = static_cast<int>(std::ceil(cutoff / o.resolution));
  PlaceGrid(target, o, radius, grid);
  grid.levels.push_back(FineLevel(NearestSquaredDistances(target, grid, radius), cutoff, o.sigma));
  const auto w = static_cast<std::size_t>(grid.width);
  const auto height = static_cast<std::size_t>(grid.height);
  std::vector<std::uint8_t> rows(w * height);  // scratch, reused by every level
  for (int h = 1; h < o.levels; ++h) {
    const auto s = static_cast<std::size_t>(1) << (h - 1);
    grid.levels.push_back(CoarserLevel(grid.levels.back(), w, height, s, rows));
  }
  return grid;
}

}  // namespace slam2d
