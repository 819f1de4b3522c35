// SPDX-License-Identifier: MIT
// Occupancy grid: exact cells of single beams, "no return", revision, growth, limits, and a
// ray-cast synthetic world scored against its ground-truth raster.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/core/map_quality.h"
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
  EXPECT_FALSE(grid.ObservedAt({3.0, 0.025}));       // nothing cleared behind it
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
    for (int b = 0; b < 90; ++b) s.ranges.push_back(1.0f + 0.05f * static_cast<float>((b * 7 + i) % 40));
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

// ---- A synthetic world: a 10 x 8 m room with a 1.5 m square pillar. ----

struct Wall {
  Eigen::Vector2d a, b;
};

std::vector<Wall> World() {
  const double x0 = 0.013, y0 = 0.017, x1 = 10.013, y1 = 8.017;  // off the cell grid
  auto box = [](double ax, double ay, double bx, double by) {
    return std::vector<Wall>{{{ax, ay}, {bx, ay}}, {{bx, ay}, {bx, by}},
                             {{bx, by}, {ax, by}}, {{ax, by}, {ax, ay}}};
  };
  std::vector<Wall> w = box(x0, y0, x1, y1);
  for (const Wall& p : box(4.27, 3.31, 5.77, 4.81)) w.push_back(p);
  return w;
}

/// Range along a ray to the nearest wall (exact ray/segment intersection).
std::optional<double> CastRay(const std::vector<Wall>& world, const Eigen::Vector2d& o,
                              const Eigen::Vector2d& d) {
  std::optional<double> best;
  for (const Wall& w : world) {
    const Eigen::Vector2d e = w.b - w.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d ao = w.a - o;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
    const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && (!best || t < *best)) best = t;
  }
  return best;
}

std::vector<PosedScan> SimulateScans(const std::vector<Wall>& world, double max_range) {
  std::vector<PosedScan> scans;
  // A loop around the pillar, 1.5 m from the walls.
  for (int i = 0; i < 120; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 120.0;
    const Pose2 pose(5.0 + 3.0 * std::cos(a), 4.0 + 2.3 * std::sin(a), a + std::numbers::pi / 2);
    LaserScan s;
    s.angle_min = -std::numbers::pi;
    s.angle_increment = std::numbers::pi / 180.0;
    s.max_range = max_range;
    for (int b = 0; b < 360; ++b) {
      const double ang = pose.theta() + s.angle_min + b * s.angle_increment;
      const auto r = CastRay(world, pose.translation(), {std::cos(ang), std::sin(ang)});
      s.ranges.push_back(static_cast<float>(r && *r < max_range ? *r : max_range));
    }
    scans.push_back({pose, s});
  }
  return scans;
}

/// Ground-truth raster: wall cells occupied, the room's interior free, the pillar's inside
/// and everything outside unknown.
MapImage GroundTruth(const std::vector<Wall>& world, double res) {
  MapImage gt;
  gt.resolution = res;
  gt.origin = {-0.5, -0.5};
  gt.width = static_cast<int>(11.0 / res);
  gt.height = static_cast<int>(9.0 / res);
  gt.cells.assign(static_cast<std::size_t>(gt.width) * gt.height, -1);
  auto cell = [&](const Eigen::Vector2d& p) -> std::int8_t& {
    const int c = static_cast<int>(std::floor((p.x() - gt.origin.x()) / res));
    const int r = static_cast<int>(std::floor((p.y() - gt.origin.y()) / res));
    return gt.cells[static_cast<std::size_t>(r) * gt.width + c];
  };
  for (int r = 0; r < gt.height; ++r) {
    for (int c = 0; c < gt.width; ++c) {
      const Eigen::Vector2d p = gt.origin + res * Eigen::Vector2d(c + 0.5, r + 0.5);
      const bool in_room = p.x() > 0.013 && p.x() < 10.013 && p.y() > 0.017 && p.y() < 8.017;
      const bool in_pillar = p.x() > 4.27 && p.x() < 5.77 && p.y() > 3.31 && p.y() < 4.81;
      if (in_room && !in_pillar) gt.cells[static_cast<std::size_t>(r) * gt.width + c] = 0;
    }
  }
  for (const Wall& w : world) {
    const int n = static_cast<int>((w.b - w.a).norm() / (res / 4)) + 1;
    for (int i = 0; i <= n; ++i) cell(w.a + (w.b - w.a) * (static_cast<double>(i) / n)) = 100;
  }
  return gt;
}

TEST(OccupancyGrid, SyntheticWorldMatchesGroundTruthRaster) {
  const std::vector<Wall> world = World();
  const std::vector<PosedScan> scans = SimulateScans(world, 30.0);
  const OccupancyGrid grid = BuildOccupancyGrid(scans);
  const MapImage map = grid.ToMapImage();
  const MapImage gt = GroundTruth(world, 0.05);
  const MapQuality q = CompareMaps(map, gt);
  // The map, like the truth, covers the room: about 200 x 160 cells.
  EXPECT_NEAR(map.width, 202, 4);
  EXPECT_NEAR(map.height, 162, 4);
  EXPECT_GE(q.precision, 0.95) << q;
  EXPECT_GE(q.recall, 0.95) << q;
  EXPECT_GE(q.free_correct, 0.97) << q;
  EXPECT_GT(q.map_free, 20000u) << q;  // most of the ~8e4 m^2/0.0025 interior cells are seen

  // The same scans at poses rotated by 3 degrees about the room centre: smeared walls, and
  // the metric must notice.
  std::vector<PosedScan> bad = scans;
  const Pose2 R = Pose2(5, 4, 0) * Pose2(0, 0, 3.0 * std::numbers::pi / 180) * Pose2(-5, -4, 0);
  for (size_t i = 0; i < bad.size(); ++i) {
    if (i % 2 == 0) bad[i].T_world_robot = R * bad[i].T_world_robot;
  }
  const MapQuality qb = CompareMaps(BuildOccupancyGrid(bad).ToMapImage(), gt);
  EXPECT_LT(qb.precision, 0.8) << qb;
  std::cout << "synthetic world: " << q << "\nrotated half the poses by 3 deg: " << qb << "\n";
}

}  // namespace
}  // namespace slam2d
