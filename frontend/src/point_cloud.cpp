// SPDX-License-Identifier: MIT
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

PointCloud2 TransformPoints(const Pose2& T_a_b, const PointCloud2& points_b) {
  const Eigen::Matrix2d R = T_a_b.rotation();
  const Eigen::Vector2d t = T_a_b.translation();
  PointCloud2 points_a;
  points_a.reserve(points_b.size());
  for (const Eigen::Vector2d& p : points_b) points_a.push_back(R * p + t);
  return points_a;
}

}  // namespace slam2d
