// SPDX-License-Identifier: MIT
// The search lattice of a correlative match, the source at each of its headings, and the
// grid's levels with the margins the scoring loops read without bounds checks.
#include <algorithm>
#include <cmath>
#include <limits>

#include "correlative_search.h"

namespace slam2d::detail {
namespace {

/// floor(v) as an int, far values clamped (they lie outside any grid either way).
int CellOf(double v) { return static_cast<int>(std::floor(std::clamp(v, -1e9, 1e9))); }

/// A point at cell v is read by some placement of the lattice.
bool Visible(const Eigen::Vector2i& v, const LikelihoodGrid& grid, const SearchLattice& l) {
  return static_cast<long long>(v.x()) + l.hi >= 0 && v.x() - l.lo < grid.width &&
         static_cast<long long>(v.y()) + l.hi >= 0 && v.y() - l.lo < grid.height;
}

/// Every read of a point at coordinate v (one axis) lies in the padded extent of that axis.
bool InMargins(int v, int pad_lo, int size, int pad_hi, const SearchLattice& l) {
  return v - l.lo >= -pad_lo && v + l.hi < size + pad_hi;
}

/// The grid's levels copied into zero-filled levels with the given margins.
void CopyWithMargins(const LikelihoodGrid& grid, PaddedLevels& padded) {
  const auto w = static_cast<std::size_t>(grid.width);
  const auto pw = static_cast<std::size_t>(padded.width);
  const auto rows = static_cast<std::size_t>(grid.height + padded.pad_y + padded.pad_y_hi);
  for (const std::vector<std::uint8_t>& level : grid.levels) {
    std::vector<std::uint8_t> copy(rows * pw, 0);
    for (std::size_t y = 0; y < static_cast<std::size_t>(grid.height); ++y) {
      std::copy_n(level.data() + y * w, w,
                  copy.data() + (y + static_cast<std::size_t>(padded.pad_y)) * pw +
                      static_cast<std::size_t>(padded.pad_x));
    }
    padded.storage.push_back(std::move(copy));
    padded.levels.push_back(padded.storage.back().data());
  }
}

}  // namespace

SearchLattice MakeLattice(const LikelihoodGrid& grid, const CorrelativeOptions& o,
                          double max_range) {
  const double res = grid.resolution;
  SearchLattice l;
  l.step = o.angular_step;
  if (l.step <= 0.0) {
    l.step = max_range > res ? std::acos(1.0 - res * res / (2.0 * max_range * max_range))
                             : o.angular_window + 1.0;
  }
  l.n_angles = o.angular_window > 0.0 ? static_cast<int>(std::ceil(o.angular_window / l.step)) : 0;
  l.window = static_cast<int>(std::ceil(o.linear_window / res));
  l.top = static_cast<int>(grid.levels.size()) - 1;
  l.stride = 1 << l.top;
  l.lo = l.window;
  l.hi = l.window + l.stride;
  return l;
}

RotatedScans RotateScans(const PointCloud2& source, const LikelihoodGrid& grid, const Pose2& guess,
                         const SearchLattice& lattice) {
  const double res = grid.resolution;
  RotatedScans out;
  out.scans.reserve(static_cast<std::size_t>(2 * lattice.n_angles + 1));
  out.cell_min = Eigen::Vector2i::Constant(std::numeric_limits<int>::max());
  out.cell_max = Eigen::Vector2i::Constant(std::numeric_limits<int>::min());
  for (int k = -lattice.n_angles; k <= lattice.n_angles; ++k) {
    const double theta = guess.theta() + k * lattice.step;
    const Pose2 T(guess.translation(), theta);
    // T * p with the rotation's cos and sin taken once (same arithmetic as Pose2::operator*).
    const double cos_t = std::cos(T.theta()), sin_t = std::sin(T.theta());
    RotatedScan scan;
    scan.cells.reserve(source.size());
    for (const Eigen::Vector2d& p : source) {
      const double qx = T.x() + cos_t * p.x() - sin_t * p.y();
      const double qy = T.y() + sin_t * p.x() + cos_t * p.y();
      const Eigen::Vector2i cell(CellOf((qx - grid.origin.x()) / res),
                                 CellOf((qy - grid.origin.y()) / res));
      scan.cells.push_back(cell);
      if (Visible(cell, grid, lattice)) {
        out.cell_min = out.cell_min.cwiseMin(cell);
        out.cell_max = out.cell_max.cwiseMax(cell);
      }
    }
    out.scans.push_back(std::move(scan));
    out.headings.push_back(theta);
  }
  return out;
}

PaddedLevels PadLevels(const LikelihoodGrid& grid, const RotatedScans& rotated,
                       const SearchLattice& lattice) {
  constexpr int kMaxPad = 512;
  const int lo = lattice.lo, hi = lattice.hi;
  PaddedLevels padded;
  if (rotated.cell_min.x() <= rotated.cell_max.x()) {  // some point is visible
    padded.pad_x = std::clamp(lo - rotated.cell_min.x(), 0, kMaxPad);
    padded.pad_y = std::clamp(lo - rotated.cell_min.y(), 0, kMaxPad);
    padded.pad_x_hi = std::clamp(rotated.cell_max.x() + hi + 1 - grid.width, 0, kMaxPad);
    padded.pad_y_hi = std::clamp(rotated.cell_max.y() + hi + 1 - grid.height, 0, kMaxPad);
  }
  padded.width = grid.width + padded.pad_x + padded.pad_x_hi;
  if (padded.pad_x == 0 && padded.pad_y == 0 && padded.pad_x_hi == 0 && padded.pad_y_hi == 0) {
    for (const std::vector<std::uint8_t>& level : grid.levels)
      padded.levels.push_back(level.data());
  } else {
    CopyWithMargins(grid, padded);
  }
  return padded;
}

void IndexReads(const LikelihoodGrid& grid, const PaddedLevels& padded,
                const SearchLattice& lattice, RotatedScan& scan) {
  scan.inside.reserve(scan.cells.size());
  for (const Eigen::Vector2i& cell : scan.cells) {
    if (!Visible(cell, grid, lattice)) continue;
    if (InMargins(cell.x(), padded.pad_x, grid.width, padded.pad_x_hi, lattice) &&
        InMargins(cell.y(), padded.pad_y, grid.height, padded.pad_y_hi, lattice)) {
      scan.inside.push_back(static_cast<std::ptrdiff_t>(cell.y() + padded.pad_y) * padded.width +
                            cell.x() + padded.pad_x);
    } else {
      scan.border.push_back(cell);
    }
  }
}

}  // namespace slam2d::detail
