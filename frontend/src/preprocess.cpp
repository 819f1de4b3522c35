// SPDX-License-Identifier: MIT
#include "slam2d/frontend/preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "slam2d/core/error.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d {

PointCloud2 Preprocess(const LaserScan& scan, const PreprocessOptions& options) {
  ScanPointsOptions gate;
  gate.min_range = options.min_range;
  gate.max_range = options.max_range;
  PointCloud2 points = ScanToPoints(scan, gate);
  if (options.voxel_size > 0.0) {
    switch (options.voxel_filter) {
      case VoxelFilter::kNone:
        break;
      case VoxelFilter::kGrid2d:
        points = VoxelDownsample(points, options.voxel_size);
        break;
    }
  }
  if (options.isolated_min_neighbors > 0) {
    points = RemoveIsolatedPoints(points, options.isolated_radius, options.isolated_min_neighbors);
  }
  return points;
}

PointCloud2 VoxelDownsample(const PointCloud2& points, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("VoxelDownsample: voxel size must be positive and finite");
  }
  const double inv = 1.0 / voxel_size;
  constexpr double kLimit = static_cast<double>(std::numeric_limits<std::int32_t>::max() / 2);
  // (key, point index); the key packs (i, j) so that sorting groups a voxel's points.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& p = points[k];
    if (!p.allFinite()) continue;
    const double fi = std::floor(p.x() * inv), fj = std::floor(p.y() * inv);
    if (std::abs(fi) > kLimit || std::abs(fj) > kLimit) {
      throw Error("VoxelDownsample: point too far from the origin for the voxel size");
    }
    // Offset to unsigned so that the packed key orders like (i, j).
    const auto i =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(fi) + (std::int64_t{1} << 31));
    const auto j =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(fj) + (std::int64_t{1} << 31));
    keyed.emplace_back((std::uint64_t{i} << 32) | j, static_cast<std::uint32_t>(k));
  }
  std::sort(keyed.begin(), keyed.end());
  PointCloud2 out;
  out.reserve(keyed.size());
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    while (b < keyed.size() && keyed[b].first == keyed[a].first) sum += points[keyed[b++].second];
    out.push_back(sum / static_cast<double>(b - a));
    a = b;
  }
  return out;
}

PointCloud2 RemoveIsolatedPoints(const PointCloud2& points, double radius,
                                 std::size_t min_neighbors) {
  if (min_neighbors == 0) return points;
  const KdTree2 tree(points);
  PointCloud2 out;
  out.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    // The point itself is among the hits.
    if (tree.Radius(p, radius).size() >= min_neighbors + 1) out.push_back(p);
  }
  return out;
}

}  // namespace slam2d
