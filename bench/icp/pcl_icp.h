// SPDX-License-Identifier: MIT
// The PCL baseline of the ICP bench, behind a PCL-free interface.
#pragma once

#include <memory>

#include "slam2d/core/pose2.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d::bench {

struct PclIcpSettings {
  double max_correspondence_distance = 0.5;  ///< m
  int max_iterations = 30;
  double translation_epsilon = 1e-4;  ///< m (PCL takes its square)
  double rotation_epsilon = 1e-4;     ///< rad (PCL takes its cosine)
  double relative_error_epsilon = 1e-4;
  /// false: stock pcl::search::KdTree (FLANN, one OpenMP region per query);
  /// true: the same ICP with a nanoflann search (no OpenMP), to isolate PCL's threading cost.
  bool nanoflann_search = false;
};

struct PclIcpOutcome {
  Pose2 T_target_source;
  bool converged = false;
};

/// pcl::IterativeClosestPoint<PointXYZ, PointXYZ> on (x, y, 0); keeps its objects between calls
/// like a user would, but sets source and target (rebuilding the target tree) every match.
class PclIcp {
 public:
  explicit PclIcp(const PclIcpSettings& settings);
  ~PclIcp();
  PclIcpOutcome Align(const PointCloud2& source, const PointCloud2& target, const Pose2& guess);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam2d::bench
