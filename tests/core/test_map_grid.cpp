// SPDX-License-Identifier: MIT
// Occupancy grid: exact cells of single beams, "no return", revision, growth, limits (a
// ray-cast synthetic world scored against its ground truth is in tests/eval).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/core/occupancy_grid.h"

namespace slam2d {
namespace {

LaserScan OneBeam(double range, double max_range = 80.0) {
  LaserScan s;
  s.angle_min = 0.0;
  s.angle_increment = 0.01;
  s.max_range = max_range;
  s.ranges = {static_cast<float>(range)};
  return s;
}

TEST(OccupancyGrid, SingleBeamFreesTheCellsItCrossesAndHitsItsEndpoint) {
  OccupancyGrid grid;  // 5 cm
  grid.InsertScan(Pose2(0.025, 0.025, 0.0), OneBeam(1.0));
  // Endpoint at x = 1.025: cell 20. Cells 0..19 along the beam are free.
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d p(0.025 + 0.05 * i, 0.025);
    EXPECT_TRUE(grid.ObservedAt(p)) << i;
    EXPECT_FLOAT_EQ(grid.LogOddsAt(p), -0.4f) << i;
  }
  EXPECT_FLOAT_EQ(grid.LogOddsAt({1.025, 0.025}), 0.85f);
  EXPECT_FALSE(grid.ObservedAt({1.075, 0.025}));
  EXPECT_FALSE(grid.ObservedAt({0.5, 0.075}));

  const MapImage m = grid.ToMapImage(0);
  EXPECT_EQ(m.width, 21);
  EXPECT_EQ(m.height, 1);
  EXPECT_EQ(m.at(0, 0), 40);   // p = 1 / (1 + e^0.4)... = 0.401
  EXPECT_EQ(m.at(20, 0), 70);  // p = 0.70
}

TEST(OccupancyGrid, DiagonalBeamIsAConnectedLine) {
  OccupancyGrid grid;
  LaserScan s = OneBeam(std::hypot(1.0, 0.6));
  grid.InsertScan(Pose2(0.025, 0.025, std::atan2(0.6, 1.0)), s);
  // Every column between sensor and endpoint has exactly one observed cell (8-connected line).
  for (int col = 0; col <= 20; ++col) {
    int observed = 0;
    for (int row = -2; row < 16; ++row) {
      observed += grid.ObservedAt({0.025 + 0.05 * col, 0.025 + 0.05 * row}) ? 1 : 0;
    }
    EXPECT_EQ(observed, 1) << "column " << col;
  }
  EXPECT_GT(grid.LogOddsAt({1.025, 0.625}), 0.0);
}

TEST(OccupancyGrid, NoReturnClearsUpToTheLimitAndMarksNothingOccupied) {
  OccupancyGridOptions o;
  o.no_return_free_range = 3.0;
  OccupancyGrid grid(o);
  grid.InsertScan(Pose2(0.0, 0.0, 0.0), OneBeam(80.0, 80.0));  // at the sensor maximum
  LaserScan inf = OneBeam(INFINITY);
  grid.InsertScan(Pose2(0.0, 1.0, 0.0), inf);
  for (double y : {0.0, 1.0}) {
    EXPECT_LT(grid.LogOddsAt({2.9, y + 0.01}), 0.0) << y;
    EXPECT_FALSE(grid.ObservedAt({3.2, y + 0.01})) << y;
  }
  const MapImage m = grid.ToMapImage();
  for (std::int8_t v : m.cells) EXPECT_LT(v, 50);

  OccupancyGridOptions none;
  none.no_return_free_range = 0.0;
  OccupancyGrid g2(none);
  g2.InsertScan(Pose2(), OneBeam(80.0, 80.0));
  EXPECT_FALSE(g2.ObservedAt({1.0, 0.01}));
  // NaN and negative readings are ignored.
  g2.InsertScan(Pose2(), OneBeam(NAN));
  g2.InsertScan(Pose2(), OneBeam(-1.0));
  EXPECT_FALSE(g2.ObservedAt({0.5, 0.01}));
}

TEST(OccupancyGrid, NoReturnStopsAtAKnownWall) {
  OccupancyGrid grid;  // no_return_free_range 5 m
  for (int i = 0; i < 3; ++i) grid.InsertScan(Pose2(0.01, 0.01, 0.0), OneBeam(2.0));
  const Eigen::Vector2d wall(2.025, 0.025);
  EXPECT_NEAR(grid.LogOddsAt(wall), 3 * 0.85, 1e-5);
  for (int i = 0; i < 10; ++i) grid.InsertScan(Pose2(0.01, 0.01, 0.0), OneBeam(80.0));  // dropouts
  EXPECT_NEAR(grid.LogOddsAt(wall), 3 * 0.85, 1e-5);  // not eroded
  EXPECT_FALSE(grid.ObservedAt({3.0, 0.025}));        // nothing cleared behind it
  EXPECT_LT(grid.LogOddsAt({1.0, 0.025}), 0.0);
}

TEST(OccupancyGrid, ClampedLogOddsLetAMovedObstacleBeRevised) {
  OccupancyGrid grid;
  for (int i = 0; i < 30; ++i) grid.InsertScan(Pose2(0.01, 0.01, 0.0), OneBeam(2.0));
  const Eigen::Vector2d obstacle(2.025, 0.025);
  EXPECT_FLOAT_EQ(grid.LogOddsAt(obstacle), 3.5f);  // clamped, not 30 * 0.85
  for (int i = 0; i < 20; ++i) grid.InsertScan(Pose2(0.01, 0.01, 0.0), OneBeam(4.0));
  EXPECT_FLOAT_EQ(grid.LogOddsAt(obstacle), -2.0f);
  const MapImage m = grid.ToMapImage(0);
  const int col = static_cast<int>(std::floor((obstacle.x() - m.origin.x()) / m.resolution));
  EXPECT_LE(m.at(col, 0), 19);  // now free in the nav2 sense
}

TEST(OccupancyGrid, GrowingGridEqualsPreSizedGrid) {
  std::vector<PosedScan> scans;
  for (int i = 0; i < 40; ++i) {
    LaserScan s;
    s.angle_min = -std::numbers::pi / 2;
    s.angle_increment = std::numbers::pi / 90;
    s.max_range = 50.0;
    for (int b = 0; b < 90; ++b)
      s.ranges.push_back(1.0f + 0.05f * static_cast<float>((b * 7 + i) % 40));
    scans.push_back({Pose2(0.5 * i, 0.3 * std::sin(0.3 * i), 0.2 * i), s});
  }
  const OccupancyGrid pre = BuildOccupancyGrid(scans);
  OccupancyGrid grown;
  for (const auto& ps : scans) grown.InsertScan(ps.T_world_robot, ps.scan);
  const MapImage a = pre.ToMapImage(), b = grown.ToMapImage();
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_NEAR((a.origin - b.origin).norm(), 0.0, 1e-9);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(pre.scansInserted(), 40u);
}

TEST(OccupancyGrid, RefusesGridsBeyondTheMemoryLimitBeforeAllocating) {
  OccupancyGridOptions o;
  o.max_bytes = 1 << 20;  // 1 MiB
  OccupancyGrid grid(o);
  EXPECT_NO_THROW(grid.InsertScan(Pose2(), OneBeam(60.0)));  // 1200 x 1 cells fit
  try {
    grid.InsertScan(Pose2(0, 0, 1.0), OneBeam(60.0));  // 650 x 1010 cells do not
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("coarser resolution"), std::string::npos) << e.what();
  }
  OccupancyGridOptions tiny;
  tiny.resolution = 1e-5;  // a 1 km map at 10 um: beyond any memory
  std::vector<PosedScan> far = {{Pose2(), OneBeam(1.0)}, {Pose2(1000, 1000, 0), OneBeam(1.0)}};
  EXPECT_THROW(BuildOccupancyGrid(far, tiny), Error);
  OccupancyGridOptions bad;
  bad.resolution = 0.0;
  EXPECT_THROW(OccupancyGrid{bad}, Error);
  EXPECT_THROW(grid.InsertScan(Pose2(NAN, 0, 0), OneBeam(1.0)), Error);
}

}  // namespace
}  // namespace slam2d
