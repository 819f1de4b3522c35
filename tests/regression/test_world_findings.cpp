// SPDX-License-Identifier: MIT
// World-file inputs found by fuzz/fuzz_world, each with its expected outcome.
#include <gtest/gtest.h>

#include <string>

#include "regression_util.h"
#include "slam2d/sim/world.h"

namespace slam2d {
namespace {

using regression::ExpectParseError;

TEST(FuzzFindingsWorld, HugeCoordinatesAreReadAsTheyAre) {
  // Coordinates whose squares overflow a double (validation must not divide by zero or loop).
  // The world is valid: the start lies square to the wall's direction from its end at the
  // origin, |start| = 1.41e308 m from the wall, far beyond the robot's clearance.
  const sim::World w = sim::ParseWorld("wall 0 0 1e308 1e308\nstart 1e308 -1e308 0\n", "w.txt");
  ASSERT_EQ(w.polygons.size(), 1u);
  const sim::Polygon& wall = w.polygons[0];
  EXPECT_FALSE(wall.closed);
  EXPECT_FALSE(wall.solid);
  EXPECT_EQ(wall.line, 1u);
  ASSERT_EQ(wall.points.size(), 2u);
  EXPECT_EQ(wall.points[0], Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(wall.points[1], Eigen::Vector2d(1e308, 1e308));
  EXPECT_TRUE(w.pillars.empty());
  EXPECT_TRUE(w.waypoints.empty());
  EXPECT_EQ(w.start.x(), 1e308);
  EXPECT_EQ(w.start.y(), -1e308);
  EXPECT_EQ(w.start.theta(), 0.0);
  EXPECT_EQ(w.start_line, 2u);
}

TEST(FuzzFindingsWorld, NonFiniteRadiusIsAParseErrorOnItsLine) {
  EXPECT_EQ(ExpectParseError([] { sim::ParseWorld("pillar 0 0 nan\n", "w.txt"); },
                             "expected a number, found 'nan'"),
            1u);
  EXPECT_EQ(ExpectParseError(
                [] { sim::ParseWorld("# a room\n\nbox 0 0 4 3\npillar 1 1 inf\n", "w.txt"); },
                "expected a number, found 'inf'"),
            4u);
}

}  // namespace
}  // namespace slam2d
