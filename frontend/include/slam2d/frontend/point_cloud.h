// SPDX-License-Identifier: MIT
// A planar point set, the input and output of every frontend step.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d {

/// 2-D points in metres, in the frame named by the variable (e.g. `points_scan`).
using PointCloud2 = std::vector<Eigen::Vector2d>;

/// Maps points from frame b into frame a: p_a = T_a_b * p_b.
PointCloud2 TransformPoints(const Pose2& T_a_b, const PointCloud2& points_b);

}  // namespace slam2d
