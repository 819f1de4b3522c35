// SPDX-License-Identifier: MIT
#include "slam2d/core/laser_scan.h"

#include <cmath>

namespace slam2d {

bool IsValidReading(const LaserScan& scan, double r) {
  if (!std::isfinite(r) || r <= 0.0) return false;
  // "No return" is stored at the maximum (81.83 m in Intel); allow for print rounding.
  if (scan.max_range > 0.0 && r >= scan.max_range - 0.01) return false;
  return true;
}

std::vector<Eigen::Vector2d> ScanToPoints(const LaserScan& scan, const ScanPointsOptions& options) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!IsValidReading(scan, r) || r < options.min_range || r > options.max_range) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    points.push_back(scan.sensor_offset * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)));
  }
  return points;
}

}  // namespace slam2d
