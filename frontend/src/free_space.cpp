// SPDX-License-Identifier: MIT
#include "slam2d/frontend/free_space.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "slam2d/core/bearing.h"

namespace slam2d {

RangeView MakeRangeView(const LaserScan& scan, double max_range) {
  RangeView v;
  v.T_robot_sensor = scan.sensor_offset;
  v.angle_min = scan.angle_min;
  v.angle_increment = scan.angle_increment;
  v.ranges.resize(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    v.ranges[i] = IsValidReading(scan, r) && r <= max_range
                      ? static_cast<float>(r)
                      : std::numeric_limits<float>::quiet_NaN();
  }
  return v;
}

namespace {

constexpr double kTwoPi = 6.283185307179586;

/// The bearing's position among the beams: 0 at the first beam, 1 at the second, in the
/// direction the beams go, from the bearing turned into [0, 2 pi) from the first beam (a
/// scanner's beams may start anywhere, 0 to 2 pi or -pi/2 to pi/2, and run either way).
double PositionOf(double bearing, const RangeView& view) {
  double from_first = bearing - view.angle_min;
  if (view.angle_increment < 0.0) from_first = -from_first;
  from_first -= kTwoPi * std::floor(from_first / kTwoPi);
  return from_first / std::abs(view.angle_increment);
}

/// PositionOf p's std::atan2 bearing. FastAtan2's bearing gives the same integer part unless a
/// beam or a turn of the circle lies within its error of it: only then is std::atan2 asked.
/// The fast bearing is turned into [0, 2 pi) by adding or taking off turns, which rounds
/// differently from PositionOf's floor by far less than that error.
double BeamIndex(const RangeView& view, const Eigen::Vector2d& p) {
  double from_first = FastAtan2(p.y(), p.x()) - view.angle_min;
  if (view.angle_increment < 0.0) from_first = -from_first;
  // Two turns at most either way; a bearing still outside [0, 2 pi) goes to std::atan2.
  for (int turn = 0; turn < 2; ++turn) {
    if (from_first < 0.0) from_first += kTwoPi;
    if (from_first >= kTwoPi) from_first -= kTwoPi;
  }
  const double doubt_angle = 2.0 * kFastAtan2MaxError + 1e-12;
  const double step = std::abs(view.angle_increment);
  const double index = from_first / step;
  // False for NaN, and for indices too large to truncate (far beyond any scan's beams).
  if (from_first > doubt_angle && from_first < kTwoPi - doubt_angle && index < 1e9) {
    const double frac = index - static_cast<double>(static_cast<std::int64_t>(index));
    const double doubt = doubt_angle / step;
    if (frac > doubt && frac < 1.0 - doubt) return index;
  }
  return PositionOf(std::atan2(p.y(), p.x()), view);
}

}  // namespace

Seen ClassifyInSensorFrame(const RangeView& view, const Eigen::Vector2d& p, double margin) {
  if (view.ranges.size() < 2 || !(view.angle_increment != 0.0)) return Seen::kUnknown;
  const double range = p.norm();
  const double f = BeamIndex(view, p);
  if (!(f >= 0.0) || f > static_cast<double>(view.ranges.size() - 1)) return Seen::kUnknown;
  const std::size_t i0 = static_cast<std::size_t>(f);
  const std::size_t i1 = std::min(i0 + 1, view.ranges.size() - 1);
  const double r0 = view.ranges[i0], r1 = view.ranges[i1];
  if (std::isnan(r0) || std::isnan(r1)) return Seen::kUnknown;
  if (std::min(r0, r1) > range + margin) return Seen::kThrough;
  if (std::abs(r0 - range) <= margin || std::abs(r1 - range) <= margin) return Seen::kHit;
  return Seen::kUnknown;
}

Seen Classify(const RangeView& view, const Eigen::Vector2d& p_robot, double margin) {
  return ClassifyInSensorFrame(view, view.T_robot_sensor.inverse() * p_robot, margin);
}

std::vector<std::uint8_t> MovedPoints(const PointCloud2& points, const Pose2& T_frame_robot,
                                      std::span<const PlacedView> views,
                                      const DynamicPointOptions& options) {
  std::vector<std::uint8_t> moved(points.size(), 0);
  // Each view's sensor frame from the points' robot frame, as a matrix: no trigonometry per point.
  std::vector<Eigen::Matrix2d> R(views.size());
  std::vector<Eigen::Vector2d> t(views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    const Pose2 T =
        views[k].view->T_robot_sensor.inverse() * views[k].T_frame_robot.inverse() * T_frame_robot;
    R[k] = T.rotation();
    t[k] = T.translation();
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    int through = 0, hit = 0;
    // Newest view first (the likeliest to hit the point); stop once the views left cannot
    // make it moved (most points: hit by the first half).
    for (std::size_t n = 0; n < views.size(); ++n) {
      const int left = static_cast<int>(views.size() - n);
      if (hit >= through + left || through + left < options.min_through) break;
      const std::size_t k = views.size() - 1 - n;
      switch (ClassifyInSensorFrame(*views[k].view, R[k] * points[i] + t[k], options.margin)) {
        case Seen::kThrough:
          ++through;
          break;
        case Seen::kHit:
          ++hit;
          break;
        case Seen::kUnknown:
          break;
      }
    }
    moved[i] = through >= options.min_through && through > hit;
  }
  return moved;
}

}  // namespace slam2d
