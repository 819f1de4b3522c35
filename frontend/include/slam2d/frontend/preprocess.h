// SPDX-License-Identifier: MIT
// Scan preprocessing: range gating, voxel filtering, isolated-point removal.
#pragma once

#include <cstddef>

#include "slam2d/core/laser_scan.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// Which voxel filter evens out the point density.
enum class VoxelFilter {
  kNone,    ///< keep every point
  kGrid2d,  ///< a 2-D grid (default): the output of pcl::VoxelGrid, ~10x cheaper per scan
};

struct PreprocessOptions {
  double min_range = 0.1;   ///< m; shorter readings (robot body, dust) are dropped
  double max_range = 30.0;  ///< m; longer readings and "no return" ones are dropped
  VoxelFilter voxel_filter = VoxelFilter::kGrid2d;
  double voxel_size = 0.05;  ///< m, edge of a square voxel; <= 0 disables the voxel filter
  /// Drop points with fewer than `isolated_min_neighbors` other points within
  /// `isolated_radius` (after voxel filtering); 0 disables it.
  std::size_t isolated_min_neighbors = 0;
  double isolated_radius = 0.3;  ///< m
};

/// Scan -> points in the robot frame (sensor offset applied), then the filters above in order.
PointCloud2 Preprocess(const LaserScan& scan, const PreprocessOptions& options = {});

/// Replaces the points of each voxel [i*v, (i+1)*v) x [j*v, (j+1)*v) by their centroid.
/// Output order: voxels sorted by (i, j). Non-finite points are dropped. Throws Error when
/// voxel_size is not positive and finite or a coordinate is too far out for 32-bit voxel keys.
PointCloud2 VoxelDownsample(const PointCloud2& points, double voxel_size);

/// Keeps the points with at least `min_neighbors` other points within `radius` (m).
PointCloud2 RemoveIsolatedPoints(const PointCloud2& points, double radius,
                                 std::size_t min_neighbors);

}  // namespace slam2d
