// SPDX-License-Identifier: MIT
// pcl::VoxelGrid behind slam2d's point type: a second implementation of VoxelDownsample, for
// its test and the preprocessing benchmark. Built only where PCL is found.
#pragma once

#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// pcl::VoxelGrid on (x, y, 0) with leaf (v, v, 1), in float precision: points within ~1e-6 m
/// of a voxel border may land on the other side. Throws Error when voxel_size is not positive
/// and finite.
PointCloud2 PclVoxelGridDownsample(const PointCloud2& points, double voxel_size);

}  // namespace slam2d
