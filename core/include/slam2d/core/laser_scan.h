// SPDX-License-Identifier: MIT
// One planar laser scan, as logged.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d {

/// A laser scan with the poses the log stamped it with. Beam i has bearing
/// angle_min + i * angle_increment in the sensor frame (radians, counter-clockwise).
struct LaserScan {
  double timestamp = 0.0;         ///< ipc timestamp, s (what relations files index)
  double logger_timestamp = 0.0;  ///< logger's relative timestamp, s
  double angle_min = 0.0;         ///< bearing of beam 0, rad
  double angle_increment = 0.0;   ///< rad between consecutive beams
  double max_range = 0.0;         ///< readings >= this are "no return" (0 = unknown)
  std::vector<float> ranges;      ///< m, one per beam
  Pose2 pose;                     ///< pose stored with the scan (raw logs: odometry)
  Pose2 odometry;                 ///< odometry pose at the scan
  bool has_odometry = true;       ///< false: the log has no odometry here (odometry is identity)
  Pose2 sensor_offset;            ///< T_robot_sensor
  std::string sensor;             ///< record type it came from (FLASER, RLASER, ...)

  double fieldOfView() const { return angle_increment * static_cast<double>(ranges.size()); }
};

struct ScanPointsOptions {
  double min_range = 0.0;   ///< m; readings below are dropped
  double max_range = 1e9;   ///< m; readings above are dropped (in addition to "no return")
};

/// Converts a scan to 2-D points in the robot frame (sensor offset applied). Drops non-finite,
/// non-positive and "no return" readings (>= scan.max_range - 1 cm when max_range is known)
/// and those outside [min_range, max_range].
std::vector<Eigen::Vector2d> ScanToPoints(const LaserScan& scan, const ScanPointsOptions& options = {});

/// True when reading `r` of `scan` is a real return (finite, positive, below max range).
bool IsValidReading(const LaserScan& scan, double r);

}  // namespace slam2d
