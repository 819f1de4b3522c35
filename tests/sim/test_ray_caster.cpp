// SPDX-License-Identifier: MIT
// Ray casting against analytic answers and against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam2d/sim/random.h"
#include "slam2d/sim/ray_caster.h"

namespace slam2d::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

World Room(double half) {
  World w;
  w.polygons.push_back(
      {{{-half, -half}, {half, -half}, {half, half}, {-half, half}}, true, false, 0});
  return w;
}

TEST(RayCaster, InsideACircleSeesTheRadiusEverywhere) {
  World w;
  w.pillars.push_back({{3.0, -2.0}, 4.5, 0});  // the robot stands inside the "pillar"
  const RayCaster caster(w, 0.7);
  for (int i = 0; i < 720; ++i) {
    const double a = -kPi + i * kPi / 360.0;
    EXPECT_NEAR(caster.Cast({3.0, -2.0}, a, 30.0), 4.5, 1e-9) << "angle " << a;
  }
}

TEST(RayCaster, CircleSeenFromOutsideMatchesTheTangentGeometry) {
  World w;
  w.pillars.push_back({{10.0, 0.0}, 1.0, 0});
  const RayCaster caster(w);
  EXPECT_NEAR(caster.Cast({0, 0}, 0.0, 30.0), 9.0, 1e-12);
  // Beam at angle a hits at t = 10 cos a - sqrt(1 - 100 sin^2 a).
  const double a = 0.05;
  EXPECT_NEAR(caster.Cast({0, 0}, a, 30.0),
              10 * std::cos(a) - std::sqrt(1 - 100 * std::sin(a) * std::sin(a)), 1e-12);
  EXPECT_EQ(caster.Cast({0, 0}, 0.2, 30.0), 30.0);  // sin(0.2) * 10 > 1: misses
}

TEST(RayCaster, BeamParallelToAWallSeesNothing) {
  World w;
  w.polygons.push_back({{{1.0, 1.0}, {25.0, 1.0}}, false, false, 0});
  const RayCaster caster(w);
  EXPECT_EQ(caster.Cast({0, 0}, 0.0, 30.0), 30.0);
  EXPECT_EQ(caster.Cast({0, 0.999}, 0.0, 30.0), 30.0);
  // Tilted just enough to reach the wall at y = 1: t = 1 / sin(a).
  const double a = 0.1;
  EXPECT_NEAR(caster.Cast({0, 0}, a, 30.0), 1.0 / std::sin(a), 1e-12);
}

TEST(RayCaster, SquareRoomAndItsCorners) {
  const RayCaster caster(Room(2.0), 1.0);
  // Into a corner.
  EXPECT_NEAR(caster.Cast({0, 0}, kPi / 4, 30.0), 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(caster.Cast({0, 0}, -3 * kPi / 4, 30.0), 2.0 * std::sqrt(2.0), 1e-12);
  // Every bearing: distance to the nearer of the walls met, 2 / max(|cos|, |sin|).
  for (int i = 0; i < 3600; ++i) {
    const double a = -kPi + i * 2 * kPi / 3600.0;
    const double expect = 2.0 / std::max(std::abs(std::cos(a)), std::abs(std::sin(a)));
    ASSERT_NEAR(caster.Cast({0, 0}, a, 30.0), expect, 1e-9) << "angle " << a;
  }
  // Max range shorter than the wall.
  EXPECT_EQ(caster.Cast({0, 0}, 0.0, 1.5), 1.5);
}

TEST(RayCaster, GridAgreesWithBruteForceOnRandomWalls) {
  Rng rng(7);
  World w;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d a(rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    const Eigen::Vector2d b = a + Eigen::Vector2d(rng.Uniform(-4, 4), rng.Uniform(-4, 4));
    w.polygons.push_back({{a, b}, false, false, 0});
  }
  for (int i = 0; i < 20; ++i)
    w.pillars.push_back({{rng.Uniform(-20, 20), rng.Uniform(-20, 20)}, rng.Uniform(0.1, 1), 0});
  const RayCaster grid(w, 1.3);
  const std::vector<Segment> segs = w.Segments();
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector2d o(rng.Uniform(-25, 25), rng.Uniform(-25, 25));
    const double a = rng.Uniform(-kPi, kPi);
    const double max_range = 15.0;
    // Brute force: every primitive.
    World one;
    double expect = max_range;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    for (const Segment& s : segs) {
      const Eigen::Vector2d e = s.b - s.a, ao = s.a - o;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-15) continue;
      const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
      const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;
      if (t >= 0 && u >= 0 && u <= 1) expect = std::min(expect, t);
    }
    for (const Circle& c : w.pillars) {
      const Eigen::Vector2d oc = o - c.center;
      const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - c.radius * c.radius);
      if (disc < 0) continue;
      const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
      if (t0 >= 0)
        expect = std::min(expect, t0);
      else if (t1 >= 0)
        expect = std::min(expect, t1);
    }
    ASSERT_NEAR(grid.Cast(o, a, max_range), expect, 1e-9) << "ray " << k;
  }
}

}  // namespace
}  // namespace slam2d::sim
