// SPDX-License-Identifier: MIT
// pcl::VoxelGrid as the oracle of VoxelDownsample (pcl_voxel_grid.h).
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

#include "slam2d/core/error.h"
#include "pcl_voxel_grid.h"

namespace slam2d {

PointCloud2 PclVoxelGridDownsample(const PointCloud2& points, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("PclVoxelGridDownsample: voxel size must be positive and finite");
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    if (p.allFinite())
      cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  PointCloud2 out;
  if (cloud->empty()) return out;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  const auto v = static_cast<float>(voxel_size);
  grid.setLeafSize(v, v, 1.0f);
  pcl::PointCloud<pcl::PointXYZ> filtered;
  grid.filter(filtered);
  out.reserve(filtered.size());
  for (const pcl::PointXYZ& p : filtered) out.emplace_back(p.x, p.y);
  return out;
}

}  // namespace slam2d
