// SPDX-License-Identifier: MIT
// Which points of a scan lie where earlier scans saw through: objects that moved.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose2.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// A scan's beams as taken: enough to tell where it saw through and where it hit something.
struct RangeView {
  Pose2 T_robot_sensor;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  /// m, one per beam; NaN where the beam had no real return (IsValidReading), which says
  /// nothing: "no return" is also what glass and black surfaces give.
  std::vector<float> ranges;
};

/// The view of `scan`: its real returns below `max_range` (m), the others NaN.
RangeView MakeRangeView(const LaserScan& scan, double max_range);

/// What one view says of a point (in the view's robot frame).
enum class Seen : std::uint8_t {
  kUnknown,  ///< outside the field of view, occluded, or no return nearby
  kHit,      ///< a beam beside it ended within `margin` of it
  kThrough,  ///< both beams beside it went on more than `margin` beyond it
};

/// A point is seen through only when both beams bracketing its bearing end more than `margin`
/// (m) beyond its range: a flat surface through the point that both beams reach, at any angle,
/// meets one of them no farther than the point (to within range * increment^2 / 8, under a
/// millimetre), so it is not seen through. What can be: a surface's end seen from the side (one
/// beam passes it, the other meets the surface beyond the point: 27 of 54,300 points in
/// Classify.StaticSurfacesAreNeverSeenThroughFromElsewhere) and an object thinner than the
/// beams' spacing (a table leg between two beams). So MovedPoints also asks for several views,
/// and for fewer views that hit the point than see through it.
Seen Classify(const RangeView& view, const Eigen::Vector2d& p_robot, double margin);
/// Classify with the point already in the view's sensor frame (no transform per call).
Seen ClassifyInSensorFrame(const RangeView& view, const Eigen::Vector2d& p_sensor, double margin);

struct DynamicPointOptions {
  double margin = 0.3;  ///< m; a beam must go this much beyond a point to see through it
  int min_through = 2;  ///< views that must see through a point for it to have moved
};

/// One earlier view and where its robot was, in the frame the points are placed in.
struct PlacedView {
  Pose2 T_frame_robot;
  const RangeView* view = nullptr;
};

/// Flags (1) the points of `points` (robot frame, placed at T_frame_robot) that at least
/// min_through views saw through and fewer views hit: what was there moved in since those
/// views were taken (a person walking beside the robot, a door closed).
std::vector<std::uint8_t> MovedPoints(const PointCloud2& points, const Pose2& T_frame_robot,
                                      std::span<const PlacedView> views,
                                      const DynamicPointOptions& options);

}  // namespace slam2d
