// SPDX-License-Identifier: MIT
// Exact k-nearest-neighbour search with a distance bound on a uniform grid: the points bucketed
// by cell, the cells searched ring by ring outwards from the query's and skipped once they lie
// beyond the k-th distance found. Serves KdTree2's bounded queries (ICP's correspondence and
// normal searches, whose bounds are a few cells), where it reads a few dozen points instead of
// descending a tree.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "slam2d/frontend/kd_tree.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d::detail {

class NearestGrid {
 public:
  /// `points` (those `tree` holds) bucketed on cells a few times their typical spacing: the
  /// median distance from a sample of points to their nearest other one, made coarser where
  /// the bounding box would need more than `max_cells` cells. Nothing for fewer than 16
  /// points, a non-finite one, or no two apart.
  static std::optional<NearestGrid> Build(const PointCloud2& points, const KdTree2& tree,
                                          std::size_t max_cells);

  double cell() const { return cell_; }

  /// Up to out.size() nearest points strictly closer than `max_distance` (finite), closest
  /// first, ties to the lower index; returns the count. Indices are into the points given.
  std::size_t Knn(const Eigen::Vector2d& query, std::span<Neighbor> out,
                  double max_distance) const;

 private:
  NearestGrid(const PointCloud2& points, const Eigen::Vector2d& origin, double cell, int nx,
              int ny);

  double cell_ = 0.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;  ///< cell c's points are [start_[c], start_[c + 1])
  PointCloud2 points_;                ///< the points in cell order
  std::vector<std::uint32_t> index_;  ///< their indices in the points given
};

}  // namespace slam2d::detail
