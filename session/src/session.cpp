// SPDX-License-Identifier: MIT
#include "slam2d/session/session.h"

#include <cmath>
#include <sstream>

namespace slam2d {

LaserGeometry GeometryOf(const LaserScan& scan) {
  return {static_cast<std::uint32_t>(scan.ranges.size()), scan.angle_min, scan.angle_increment,
          scan.max_range};
}

std::string GeometryMismatch(const LaserGeometry& session, const LaserGeometry& log) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::ostringstream os;
  if (session.beams != log.beams) {
    os << "the session's laser has " << session.beams << " beams, the log's " << log.beams;
  } else if (std::abs(session.angle_min - log.angle_min) > 1e-6) {
    os << "the session's first beam is at " << session.angle_min * kDeg << " deg, the log's at "
       << log.angle_min * kDeg << " deg";
  } else if (std::abs(session.angle_increment - log.angle_increment) > 1e-6) {
    os << "the session's beams are " << session.angle_increment * kDeg << " deg apart, the log's "
       << log.angle_increment * kDeg << " deg";
  } else if (session.max_range > 0.0 && log.max_range > 0.0 &&
             std::abs(session.max_range - log.max_range) > 0.01) {
    os << "the session's laser reaches " << session.max_range << " m, the log's " << log.max_range
       << " m";
  }
  return os.str();
}

PointCloud2 SessionMapPoints(const Session& session) {
  PointCloud2 map;
  std::size_t n = 0;
  for (const SessionKeyframe& k : session.keyframes) n += k.points.size();
  map.reserve(n);
  for (const SessionKeyframe& k : session.keyframes) {
    for (const Eigen::Vector2d& p : k.points) map.push_back(k.pose * p);
  }
  return map;
}

}  // namespace slam2d
