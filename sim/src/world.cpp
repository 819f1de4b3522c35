// SPDX-License-Identifier: MIT
// World geometry and validation.
#include "slam2d/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d::sim {

namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Orientation of c relative to the line a -> b: +1 left, -1 right, 0 collinear.
int Orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double v = Cross(b - a, c - a);
  const double eps = 1e-12 * std::max(1.0, (b - a).squaredNorm() + (c - a).squaredNorm());
  return v > eps ? 1 : (v < -eps ? -1 : 0);
}

bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return p.x() >= std::min(a.x(), b.x()) - 1e-12 && p.x() <= std::max(a.x(), b.x()) + 1e-12 &&
         p.y() >= std::min(a.y(), b.y()) - 1e-12 && p.y() <= std::max(a.y(), b.y()) + 1e-12;
}

std::string Fmt(const Eigen::Vector2d& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", p.x(), p.y());
  return buf;
}

void AppendSegments(const Polygon& poly, std::vector<Segment>& out) {
  const std::size_t n = poly.points.size();
  for (std::size_t i = 0; i + 1 < n; ++i) out.push_back({poly.points[i], poly.points[i + 1]});
  if (poly.closed && n >= 3) out.push_back({poly.points[n - 1], poly.points[0]});
}

void CheckPolygon(const Polygon& poly, const std::string& file) {
  const std::size_t need = poly.closed ? 3 : 2;
  if (poly.points.size() < need) {
    throw ParseError(file, poly.line,
                     poly.closed ? "a closed polygon needs at least 3 points"
                                 : "a wall needs at least 2 points");
  }
  std::vector<Segment> edges;
  AppendSegments(poly, edges);
  const std::size_t n = edges.size();
  for (std::size_t i = 0; i < n; ++i) {
    if ((edges[i].b - edges[i].a).norm() < 1e-9) {
      throw ParseError(file, poly.line,
                       "repeated point " + Fmt(edges[i].a) + " (zero-length wall)");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (poly.closed && i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share one point; they may not fold back onto each other.
        const Segment& e1 = edges[i];
        const Segment& e2 = edges[j];
        const Eigen::Vector2d d1 = e1.b - e1.a, d2 = e2.b - e2.a;
        if (std::abs(Cross(d1, d2)) <= 1e-12 * d1.norm() * d2.norm() && d1.dot(d2) < 0.0) {
          throw ParseError(file, poly.line,
                           "polygon folds back on itself at " + Fmt(j == i + 1 ? e1.b : e1.a));
        }
        continue;
      }
      if (SegmentsIntersect(edges[i].a, edges[i].b, edges[j].a, edges[j].b)) {
        throw ParseError(file, poly.line,
                         "self-intersecting " + std::string(poly.closed ? "polygon" : "wall") +
                             ": edge " + Fmt(edges[i].a) + "-" + Fmt(edges[i].b) +
                             " crosses edge " + Fmt(edges[j].a) + "-" + Fmt(edges[j].b));
      }
    }
  }
}

/// Throws when the robot (a disc of radius `clearance`) at p would overlap a wall or obstacle.
void CheckFreePoint(const World& world, const Eigen::Vector2d& p, double clearance,
                    const std::string& what, const std::string& file, std::size_t line) {
  for (const Polygon& poly : world.polygons) {
    if (poly.solid && PointInPolygon(p, poly.points)) {
      throw ParseError(file, line,
                       what + " " + Fmt(p) + " is inside a wall (the solid polygon of line " +
                           std::to_string(poly.line) + ")");
    }
    std::vector<Segment> edges;
    AppendSegments(poly, edges);
    for (const Segment& s : edges) {
      const double d = PointSegmentDistance(p, s.a, s.b);
      if (d < clearance) {
        char buf[160];
        std::snprintf(
            buf, sizeof buf,
            " is inside a wall: %.3f m from the wall of line %zu (the robot needs %.3f m)", d,
            poly.line, clearance);
        throw ParseError(file, line, what + " " + Fmt(p) + buf);
      }
    }
  }
  for (const Circle& c : world.pillars) {
    if ((p - c.center).norm() < c.radius + clearance) {
      throw ParseError(
          file, line,
          what + " " + Fmt(p) + " is inside the pillar of line " + std::to_string(c.line));
    }
  }
}

}  // namespace

std::vector<Segment> World::Segments() const {
  std::vector<Segment> out;
  for (const Polygon& poly : polygons) AppendSegments(poly, out);
  return out;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> World::Bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf), hi(-inf, -inf);
  for (const Polygon& poly : polygons) {
    for (const Eigen::Vector2d& p : poly.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  for (const Circle& c : pillars) {
    lo = lo.cwiseMin(c.center - Eigen::Vector2d::Constant(c.radius));
    hi = hi.cwiseMax(c.center + Eigen::Vector2d::Constant(c.radius));
  }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
  return {lo, hi};
}

bool SegmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                       const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  const int o1 = Orientation(p1, p2, q1), o2 = Orientation(p1, p2, q2);
  const int o3 = Orientation(q1, q2, p1), o4 = Orientation(q1, q2, p2);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && OnSegment(p1, p2, q1)) return true;
  if (o2 == 0 && OnSegment(p1, p2, q2)) return true;
  if (o3 == 0 && OnSegment(q1, q2, p1)) return true;
  if (o4 == 0 && OnSegment(q1, q2, p2)) return true;
  return false;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool PointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

void ValidateWorld(const World& world, const std::string& file, const WorldCheckOptions& options) {
  for (const Polygon& poly : world.polygons) CheckPolygon(poly, file);
  for (const Circle& c : world.pillars) {
    if (!(c.radius > 0.0)) throw ParseError(file, c.line, "pillar radius must be positive");
  }
  CheckFreePoint(world, world.start.translation(), options.clearance, "start", file,
                 world.start_line);
  const std::vector<Segment> walls = world.Segments();
  Eigen::Vector2d prev = world.start.translation();
  for (std::size_t i = 0; i < world.waypoints.size(); ++i) {
    const Eigen::Vector2d& w = world.waypoints[i];
    const std::size_t line = i < world.waypoint_lines.size() ? world.waypoint_lines[i] : 0;
    CheckFreePoint(world, w, options.clearance, "waypoint", file, line);
    for (const Segment& s : walls) {
      if (SegmentsIntersect(prev, w, s.a, s.b)) {
        throw ParseError(file, line,
                         "the way from " + Fmt(prev) + " to waypoint " + Fmt(w) +
                             " goes through the wall " + Fmt(s.a) + "-" + Fmt(s.b));
      }
    }
    for (const Circle& c : world.pillars) {
      if (PointSegmentDistance(c.center, prev, w) < c.radius) {
        throw ParseError(file, line,
                         "the way from " + Fmt(prev) + " to waypoint " + Fmt(w) +
                             " goes through the pillar at " + Fmt(c.center));
      }
    }
    prev = w;
  }
}

World TourFrom(const World& world, std::size_t index) {
  if (index == 0) return world;
  const std::vector<Eigen::Vector2d>& w = world.waypoints;
  if (index >= w.size()) {
    throw Error("the tour has " + std::to_string(w.size()) + " waypoints: no waypoint " +
                std::to_string(index) + " to start at");
  }
  World out = world;
  const Eigen::Vector2d ahead = w[(index + 1) % w.size()] - w[index];
  out.start = Pose2(w[index], ahead.norm() > 0.0 ? std::atan2(ahead.y(), ahead.x()) : 0.0);
  out.waypoints.assign(w.begin() + static_cast<std::ptrdiff_t>(index) + 1, w.end());
  if ((w.back() - world.start.translation()).norm() > 1e-9) {
    out.waypoints.push_back(world.start.translation());
  }
  out.waypoints.insert(out.waypoints.end(), w.begin(),
                       w.begin() + static_cast<std::ptrdiff_t>(index) + 1);
  out.waypoint_lines.assign(out.waypoints.size(), 0);
  ValidateWorld(out, "<" + world.name + " from waypoint " + std::to_string(index) + ">");
  return out;
}

}  // namespace slam2d::sim
