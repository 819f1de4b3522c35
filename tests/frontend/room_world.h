// SPDX-License-Identifier: MIT
// A tiny polygon world and an exact ray caster for frontend tests and the ICP bench
// (independent of sim/, so the frontend's ground truth does not depend on the simulator).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose2.h"

namespace slam2d::testing {

struct Segment {
  Eigen::Vector2d a, b;
};
using World = std::vector<Segment>;

inline void AddBox(World& w, double x0, double y0, double x1, double y1) {
  w.push_back({{x0, y0}, {x1, y0}});
  w.push_back({{x1, y0}, {x1, y1}});
  w.push_back({{x1, y1}, {x0, y1}});
  w.push_back({{x0, y1}, {x0, y0}});
}

/// A 10 m x 8 m room (corners at (0,0) and (10,8)) with three boxes and a wall stub.
inline World RoomWorld() {
  World w;
  AddBox(w, 0.0, 0.0, 10.0, 8.0);
  AddBox(w, 2.0, 5.5, 3.0, 6.5);
  AddBox(w, 7.0, 1.0, 8.5, 1.6);
  AddBox(w, 6.0, 5.0, 6.4, 7.0);
  w.push_back({{4.0, 0.0}, {4.0, 1.5}});
  return w;
}

/// Two parallel walls 2 m apart along x from x = -50 to 50 (the corridor axis is x).
inline World CorridorWorld() {
  return {{{-50.0, -1.0}, {50.0, -1.0}}, {{-50.0, 1.0}, {50.0, 1.0}}};
}

/// Distance along the ray from o in direction d (unit) to the nearest segment, or inf.
inline double CastRay(const World& world, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : world) {
    const Eigen::Vector2d e = s.b - s.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d w = s.a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 1e-9 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

struct ScanSpec {
  int beams = 360;
  double angle_min = -std::numbers::pi;
  double angle_increment = 2.0 * std::numbers::pi / 360.0;
  double max_range = 20.0;    ///< "no return" value
  double noise_std = 0.0;     ///< m, Gaussian range noise
  double outlier_rate = 0.0;  ///< fraction of beams replaced by a random short range
};

/// Scan of `world` from robot pose T_world_robot (sensor at the robot origin).
inline LaserScan RayCastScan(const World& world, const Pose2& T_world_robot, const ScanSpec& spec,
                             std::mt19937* rng = nullptr) {
  LaserScan scan;
  scan.angle_min = spec.angle_min;
  scan.angle_increment = spec.angle_increment;
  scan.max_range = spec.max_range;
  scan.pose = T_world_robot;
  scan.odometry = T_world_robot;
  scan.ranges.resize(static_cast<std::size_t>(spec.beams));
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < spec.beams; ++i) {
    const double a = T_world_robot.theta() + spec.angle_min + i * spec.angle_increment;
    double r = CastRay(world, T_world_robot.translation(), {std::cos(a), std::sin(a)});
    if (!(r < spec.max_range)) {
      r = spec.max_range;
    } else if (rng != nullptr) {
      if (spec.outlier_rate > 0.0 && uniform(*rng) < spec.outlier_rate) {
        r = 0.3 + uniform(*rng) * r * 0.9;
      } else if (spec.noise_std > 0.0) {
        r += spec.noise_std * noise(*rng);
      }
    }
    scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

}  // namespace slam2d::testing
