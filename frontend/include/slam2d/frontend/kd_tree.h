// SPDX-License-Identifier: MIT
// A 2-D KD-tree over a fixed point set (nanoflann, instantiated in kd_tree.cpp only).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// One search hit: index into KdTree2::points() and squared Euclidean distance (m^2).
struct Neighbor {
  std::size_t index = 0;
  double distance_sq = 0.0;
};

/// Whether a KdTree2 also buckets its points on a grid for bounded queries.
enum class QueryGrid {
  kNone,
  /// Nearest() and the bounded Knn() with a bound of a few grid cells (ICP's correspondence
  /// and normal searches) read the grid's cells instead of descending the tree, for a build
  /// of about a tree's cost again. It pays where one tree serves many matches (the
  /// localiser's fixed map: its CPU 0.135 -> 0.117 s on data/office_b), not for a target
  /// matched a few times (tracking's local map, a scan pair: no faster, or slower).
  kBuild,
};

/// KD-tree over a copy of `points`, built once in the constructor and then read-only, so one
/// tree (e.g. of a keyframe) serves any number of queries and matches, also from several
/// threads at once. Exact (not approximate) nearest neighbours, Euclidean metric; among
/// neighbours at exactly the same distance either may come first.
class KdTree2 {
 public:
  /// Builds the tree; `leaf_size` is nanoflann's maximum number of points per leaf.
  explicit KdTree2(PointCloud2 points, std::size_t leaf_size = 10,
                   QueryGrid grid = QueryGrid::kNone);
  ~KdTree2();
  KdTree2(KdTree2&&) noexcept;
  KdTree2& operator=(KdTree2&&) noexcept;
  KdTree2(const KdTree2&) = delete;
  KdTree2& operator=(const KdTree2&) = delete;

  /// The indexed points (same order as given).
  const PointCloud2& points() const;
  std::size_t size() const { return points().size(); }
  bool empty() const { return points().empty(); }

  /// The nearest point strictly closer than `max_distance` (m), or nullopt.
  std::optional<Neighbor> Nearest(
      const Eigen::Vector2d& query,
      double max_distance = std::numeric_limits<double>::infinity()) const;
  /// Up to `k` nearest points, closest first.
  std::vector<Neighbor> Knn(const Eigen::Vector2d& query, std::size_t k) const;
  /// The same into a caller's buffer (k = out.size(), no allocation), only points strictly
  /// closer than `max_distance` (m); returns the count found.
  std::size_t Knn(const Eigen::Vector2d& query, std::span<Neighbor> out,
                  double max_distance = std::numeric_limits<double>::infinity()) const;
  /// All points within `radius` (m), closest first.
  std::vector<Neighbor> Radius(const Eigen::Vector2d& query, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam2d
