// SPDX-License-Identifier: MIT
// The world format, its validation and the built-in worlds.
#include <gtest/gtest.h>

#include <string>

#include "slam2d/core/error.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/world.h"

namespace slam2d::sim {
namespace {

const char* kGood =
    "# a room with a pillar\n"
    "name room\n"
    "polygon 0 0 10 0 10 6 0 6\n"
    "wall 5 0 5 2.5   # a partition\n"
    "box 7 4 8 5\n"
    "pillar 2 4 0.3\n"
    "start 1 1 90\n"
    "waypoint 1 5\n"
    "waypoint 9 3\n";

/// The ParseError of parsing `text` (fails the test when there is none).
ParseError ErrorOf(const std::string& text) {
  try {
    ParseWorld(text, "w.txt");
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ParseError("", 0, "");
}

TEST(WorldFormat, ParsesEveryItem) {
  const World w = ParseWorld(kGood, "w.txt");
  EXPECT_EQ(w.name, "room");
  ASSERT_EQ(w.polygons.size(), 3u);
  EXPECT_TRUE(w.polygons[0].closed);
  EXPECT_FALSE(w.polygons[0].solid);
  EXPECT_FALSE(w.polygons[1].closed);
  EXPECT_TRUE(w.polygons[2].solid);
  EXPECT_EQ(w.polygons[1].line, 4u);
  ASSERT_EQ(w.pillars.size(), 1u);
  EXPECT_DOUBLE_EQ(w.pillars[0].radius, 0.3);
  EXPECT_TRUE(w.start.isApprox(Pose2(1, 1, 1.5707963267948966), 1e-12));
  ASSERT_EQ(w.waypoints.size(), 2u);
  EXPECT_EQ(w.Segments().size(), 4u + 1u + 4u);
}

TEST(WorldFormat, FormatParsesBackToTheSameWorld) {
  for (const std::string& name : BuiltinWorldNames()) {
    const World w = BuiltinWorld(name);
    const std::string text = FormatWorld(w);
    const World back = ParseWorld(text, name);
    EXPECT_EQ(FormatWorld(back), text) << name;
    ASSERT_EQ(back.Segments().size(), w.Segments().size());
    for (std::size_t i = 0; i < w.Segments().size(); ++i) {
      EXPECT_EQ(back.Segments()[i].a, w.Segments()[i].a);
    }
  }
}

TEST(WorldFormat, SyntaxErrorsNameFileAndLine) {
  EXPECT_STREQ(ErrorOf("polygon 0 0 1 0 1 1\nstart 0.5 0.2 0\nfloor 1 2\n").what(),
               "w.txt:3: unknown item 'floor' (expected name, wall, polygon, solid, box, pillar, "
               "start or waypoint)");
  EXPECT_EQ(ErrorOf("polygon 0 0 10 0 10 x\nstart 1 1 0\n").line(), 1u);
  EXPECT_EQ(ErrorOf("polygon 0 0 10 0 10\nstart 1 1 0\n").line(), 1u);        // odd count
  EXPECT_EQ(ErrorOf("polygon 0 0 10 0 10 10\nstart 1 1\n").line(), 2u);       // missing heading
  EXPECT_EQ(ErrorOf("polygon 0 0 10 0 10 10\n").line(), 0u);                  // no start
  EXPECT_EQ(ErrorOf("wall 0 0 5 5\nstart 1 0 0\nbox 3 3 2 4\n").line(), 3u);  // inverted box
  EXPECT_EQ(ErrorOf("wall 0 0 5 0\nstart 1 1 0\npillar 3 3 -1\n").line(), 3u);
}

TEST(WorldFormat, SelfIntersectingPolygonIsRejected) {
  const ParseError e = ErrorOf("# bow tie\n\npolygon 0 0 10 10 10 0 0 10\nstart 5 1 0\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_NE(std::string(e.what()).find("w.txt:3: self-intersecting polygon"), std::string::npos)
      << e.what();
  EXPECT_EQ(ErrorOf("wall 0 0 4 0 4 4 2 -1\nstart 1 1 0\n").line(),
            1u);                                                     // polyline crossing itself
  EXPECT_EQ(ErrorOf("wall 0 0 4 0 2 0\nstart 1 1 0\n").line(), 1u);  // folding back
}

TEST(WorldFormat, WaypointInsideAWallIsRejected) {
  const std::string room = "polygon 0 0 10 0 10 6 0 6\nbox 4 2 6 4\nstart 1 1 0\n";
  ParseError e = ErrorOf(room + "waypoint 1 5\nwaypoint 5 3\n");  // inside the box
  EXPECT_EQ(e.line(), 5u);
  EXPECT_NE(std::string(e.what()).find("w.txt:5: waypoint (5.000, 3.000) is inside a wall"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(ErrorOf(room + "waypoint 9.9 5\n").line(), 4u);  // closer than the robot radius
  EXPECT_EQ(ErrorOf(room + "waypoint 12 3\n").line(), 4u);   // through the outer wall
  EXPECT_EQ(ErrorOf(room + "waypoint 1 5\nwaypoint 9 3\n").line(), 5u);  // leg crosses the box
  EXPECT_EQ(ErrorOf("polygon 0 0 10 0 10 6 0 6\nstart 0.1 1 0\n").line(), 2u);  // start in the wall
}

TEST(WorldFormat, ReadingAMissingFileIsAParseError) {
  EXPECT_THROW(ReadWorld("/nonexistent/world.txt"), ParseError);
}

TEST(BuiltinWorlds, AllAreValidAndUnknownNamesAreErrors) {
  for (const std::string& name : BuiltinWorldNames()) {
    const World w = BuiltinWorld(name);
    EXPECT_EQ(w.name, name);
    EXPECT_FALSE(w.waypoints.empty());
  }
  const auto [lo, hi] = BuiltinWorld("building").Bounds();
  EXPECT_DOUBLE_EQ(hi.x() - lo.x(), 60.0);
  EXPECT_DOUBLE_EQ(hi.y() - lo.y(), 40.0);
  EXPECT_THROW(BuiltinWorld("castle"), Error);
}

}  // namespace
}  // namespace slam2d::sim
