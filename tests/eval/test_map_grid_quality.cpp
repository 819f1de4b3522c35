// SPDX-License-Identifier: MIT
// An occupancy grid built from a ray-cast synthetic world, scored against its ground-truth
// raster with CompareMaps: the map must agree, and smeared poses must make the score drop.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <vector>

#include "slam2d/core/occupancy_grid.h"
#include "slam2d/eval/map_quality.h"

namespace slam2d {
namespace {

// A 10 x 8 m room with a 1.5 m square pillar.

struct Wall {
  Eigen::Vector2d a, b;
};

std::vector<Wall> World() {
  const double x0 = 0.013, y0 = 0.017, x1 = 10.013, y1 = 8.017;  // off the cell grid
  auto box = [](double ax, double ay, double bx, double by) {
    return std::vector<Wall>{
        {{ax, ay}, {bx, ay}}, {{bx, ay}, {bx, by}}, {{bx, by}, {ax, by}}, {{ax, by}, {ax, ay}}};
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
