// SPDX-License-Identifier: MIT
#include "nearest_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace slam2d::detail {
namespace {

/// The k best hits so far, closest first; ties go to the lower index.
class Best {
 public:
  Best(std::span<Neighbor> out, double max_distance_sq) : out_(out), bound_(max_distance_sq) {}

  /// Squared distance beyond which no point can enter (at it, only a tie of a lower index).
  double bound() const { return bound_; }
  std::size_t size() const { return size_; }

  void Offer(std::uint32_t index, double d) {
    const std::size_t k = out_.size();
    if (size_ < k) {
      if (!(d < bound_)) return;  // strictly within the caller's distance
    } else if (d > bound_ || (d == bound_ && index > out_[k - 1].index)) {
      return;
    }
    std::size_t i = std::min(size_, k - 1);
    while (i > 0 && (out_[i - 1].distance_sq > d ||
                     (out_[i - 1].distance_sq == d && out_[i - 1].index > index))) {
      out_[i] = out_[i - 1];
      --i;
    }
    out_[i] = {index, d};
    if (size_ < k) ++size_;
    if (size_ == k) bound_ = out_[k - 1].distance_sq;
  }

 private:
  std::span<Neighbor> out_;
  std::size_t size_ = 0;
  double bound_;
};

}  // namespace

std::optional<NearestGrid> NearestGrid::Build(const PointCloud2& points, const KdTree2& tree,
                                              std::size_t max_cells) {
  constexpr std::size_t kSamples = 64;
  constexpr double kSpacings = 3.0;  // a cell holds a few points along a wall
  if (points.size() < 16 || points.size() >= std::numeric_limits<std::uint32_t>::max()) {
    return std::nullopt;
  }
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const Eigen::Vector2d& p : points) {
    if (!p.allFinite()) return std::nullopt;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::vector<double> spacing;
  spacing.reserve(kSamples);
  const std::size_t step = std::max<std::size_t>(1, points.size() / kSamples);
  for (std::size_t i = 0; i < points.size() && spacing.size() < kSamples; i += step) {
    std::array<Neighbor, 2> hits;
    if (tree.Knn(points[i], std::span<Neighbor>(hits)) == 2 && hits[1].distance_sq > 0.0) {
      spacing.push_back(std::sqrt(hits[1].distance_sq));
    }
  }
  if (spacing.empty()) return std::nullopt;
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  double cell = kSpacings * spacing[spacing.size() / 2];
  const Eigen::Vector2d extent = hi - lo;
  const auto cells_along = [&](double e) { return std::floor(e / cell) + 1.0; };
  while (cells_along(extent.x()) * cells_along(extent.y()) > static_cast<double>(max_cells)) {
    cell *= 1.25;
  }
  return NearestGrid(points, lo, cell, static_cast<int>(cells_along(extent.x())),
                     static_cast<int>(cells_along(extent.y())));
}

NearestGrid::NearestGrid(const PointCloud2& points, const Eigen::Vector2d& origin, double cell,
                         int nx, int ny)
    : cell_(cell), origin_(origin), nx_(nx), ny_(ny) {
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> of(points.size());
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d d = (points[i] - origin_) / cell_;
    const int cx = std::min(static_cast<int>(d.x()), nx_ - 1);
    const int cy = std::min(static_cast<int>(d.y()), ny_ - 1);
    of[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
    ++start_[of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  points_.resize(points.size());
  index_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {  // in index order within each cell
    const std::uint32_t slot = fill[of[i]]++;
    points_[slot] = points[i];
    index_[slot] = static_cast<std::uint32_t>(i);
  }
}

std::size_t NearestGrid::Knn(const Eigen::Vector2d& query, std::span<Neighbor> out,
                             double max_distance) const {
  if (out.empty() || !(max_distance > 0.0)) return 0;
  Best best(out, max_distance * max_distance);
  const Eigen::Vector2d d = (query - origin_) / cell_;
  // The caller bounds max_distance by a few cells, so a query the bound lets reach the grid
  // has cell coordinates of a few cells beyond it at most; farther ones find nothing.
  const double reach = max_distance / cell_ + 2.0;
  if (!(d.x() > -reach && d.y() > -reach && d.x() < nx_ + reach && d.y() < ny_ + reach)) {
    return 0;
  }
  const int cx = static_cast<int>(std::floor(d.x()));
  const int cy = static_cast<int>(std::floor(d.y()));
  // Distance from the query to its own cell's nearest side: ring r >= 1 lies at least
  // (r - 1) cells plus this away.
  const double fx = (d.x() - cx) * cell_, fy = (d.y() - cy) * cell_;
  const double margin = std::min(std::min(fx, cell_ - fx), std::min(fy, cell_ - fy));
  const auto scan_cell = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return;
    // The cell's own distance from the query (0 inside).
    const double x0 = origin_.x() + i * cell_, y0 = origin_.y() + j * cell_;
    const double gx = std::max(0.0, std::max(x0 - query.x(), query.x() - (x0 + cell_)));
    const double gy = std::max(0.0, std::max(y0 - query.y(), query.y() - (y0 + cell_)));
    if (gx * gx + gy * gy > best.bound()) return;
    const auto c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                   static_cast<std::size_t>(i);
    for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
      const double ex = points_[s].x() - query.x(), ey = points_[s].y() - query.y();
      best.Offer(index_[s], ex * ex + ey * ey);
    }
  };
  scan_cell(cx, cy);
  for (int r = 1;; ++r) {
    const double ring = (r - 1) * cell_ + margin;
    if (ring * ring > best.bound()) break;
    for (int i = cx - r; i <= cx + r; ++i) {
      scan_cell(i, cy - r);
      scan_cell(i, cy + r);
    }
    for (int j = cy - r + 1; j <= cy + r - 1; ++j) {
      scan_cell(cx - r, j);
      scan_cell(cx + r, j);
    }
  }
  return best.size();
}

}  // namespace slam2d::detail
