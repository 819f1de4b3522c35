// SPDX-License-Identifier: MIT
// 2-D polygonal worlds for the simulator and their text format.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d::sim {

/// A wall segment from a to b, world frame, m.
struct Segment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

/// A chain of walls. `closed` joins the last point to the first; a `solid` closed polygon is
/// an obstacle (its inside is not free space), otherwise it is an outline the robot may be in.
struct Polygon {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
  bool solid = false;
  std::size_t line = 0;  ///< source line in the world file (0 = built in)
};

/// A round pillar (solid), m.
struct Circle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  std::size_t line = 0;
};

/// A world: walls, pillars, the robot's start pose and its tour (waypoints, m).
struct World {
  std::string name;
  std::vector<Polygon> polygons;
  std::vector<Circle> pillars;
  Pose2 start;
  std::size_t start_line = 0;
  std::vector<Eigen::Vector2d> waypoints;
  std::vector<std::size_t> waypoint_lines;  ///< parallel to waypoints (0 = built in)

  /// Every wall as a segment (closed polygons include their closing edge).
  std::vector<Segment> Segments() const;
  /// Axis-aligned bounds of all walls and pillars: (min, max).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> Bounds() const;
};

/// World text format, one item per line, '#' starts a comment, units m and degrees:
///
///     name office
///     wall x1 y1 x2 y2 [x3 y3 ...]       open polyline of walls
///     polygon x1 y1 x2 y2 x3 y3 [...]    closed outline (the robot may be inside)
///     solid x1 y1 x2 y2 x3 y3 [...]      closed solid obstacle
///     box xmin ymin xmax ymax            solid rectangle
///     pillar cx cy radius                solid circle
///     start x y heading_deg
///     waypoint x y                       tour, in order
///
/// Reading validates the world (see ValidateWorld) and throws ParseError("FILE:LINE: ...").
World ReadWorld(const std::string& path);
/// Parses world text; `file` names it in error messages.
World ParseWorld(const std::string& text, const std::string& file);
/// Writes the world in the text format above (deterministic, fixed decimals), atomically.
void WriteWorld(const std::string& path, const World& world);
/// The text WriteWorld writes.
std::string FormatWorld(const World& world);

struct WorldCheckOptions {
  double clearance =
      0.25;  ///< m; the robot's radius: waypoints and the tour keep this far from walls
};

/// Checks a world: no self-intersecting polygon or polyline, positive pillar radii, start and
/// waypoints not inside a solid nor closer than `clearance` to a wall, no tour leg crossing a
/// wall. Throws ParseError(file, line of the offending item, message).
void ValidateWorld(const World& world, const std::string& file,
                   const WorldCheckOptions& options = {});

/// The world with its tour started at waypoint `index` instead (another start pose on the same
/// tour): the robot starts there facing the next waypoint, drives to the tour's end, back to
/// the original start (when the tour does not end there) and on through the waypoints up to
/// `index`. Index 0 returns the world unchanged. Throws Error when `index` is not a waypoint
/// and ParseError (ValidateWorld) when a new leg crosses a wall.
World TourFrom(const World& world, std::size_t index);

/// True when segments [p1, p2] and [q1, q2] intersect or touch.
bool SegmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                       const Eigen::Vector2d& q1, const Eigen::Vector2d& q2);
/// Distance from point p to segment [a, b], m.
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);
/// Even-odd point-in-polygon test.
bool PointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);

}  // namespace slam2d::sim
