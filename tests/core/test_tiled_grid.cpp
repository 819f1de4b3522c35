// SPDX-License-Identifier: MIT
// The tiled occupancy grid against the dense one (a second implementation of the same ray
// casting): every cell equal on random scans and on a shipped log; memory that follows the
// area seen; and the compact scan store giving back every reading bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "slam2d/core/carmen.h"
#include "slam2d/core/compact_scans.h"
#include "slam2d/core/error.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/tiled_occupancy_grid.h"

namespace slam2d {
namespace {

/// Random scans around a random walk: hits, "no return" (max range and inf), NaN, zeros and
/// readings below min_range, so every kind of beam is traced.
std::vector<PosedScan> RandomScans(unsigned seed, int count, double spread) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PosedScan> scans;
  Pose2 pose(-spread * u(rng), spread * (u(rng) - 0.5), 0.0);
  for (int i = 0; i < count; ++i) {
    LaserScan s;
    s.angle_min = -std::numbers::pi / 2;
    s.angle_increment = std::numbers::pi / 180;
    s.max_range = 12.0;
    s.sensor_offset = Pose2(0.1, 0.02, 0.05);
    for (int b = 0; b < 181; ++b) {
      const double k = u(rng);
      float r = static_cast<float>(0.3 + 11.0 * u(rng));
      if (k < 0.05) r = 12.0f;
      else if (k < 0.07) r = std::numeric_limits<float>::infinity();
      else if (k < 0.08) r = std::numeric_limits<float>::quiet_NaN();
      else if (k < 0.09) r = 0.0f;
      s.ranges.push_back(r);
    }
    scans.push_back({pose, s});
    pose = pose * Pose2(spread * 0.05 * u(rng), 0.3 * (u(rng) - 0.5), 0.8 * (u(rng) - 0.5));
  }
  return scans;
}

/// Every cell of the dense grid's rectangle, and the maps, equal bit for bit.
void ExpectSameGrid(const OccupancyGrid& dense, const TiledOccupancyGrid& tiled) {
  const double res = dense.options().resolution;
  std::size_t observed = 0;
  for (int y = 0; y < dense.height(); ++y) {
    for (int x = 0; x < dense.width(); ++x) {
      const Eigen::Vector2d p = dense.origin() + res * Eigen::Vector2d(x + 0.5, y + 0.5);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(dense.LogOddsAt(p)),
                std::bit_cast<std::uint64_t>(tiled.LogOddsAt(p)))
          << "cell " << x << ", " << y;
      ASSERT_EQ(dense.ObservedAt(p), tiled.ObservedAt(p)) << "cell " << x << ", " << y;
      observed += dense.ObservedAt(p) ? 1 : 0;
    }
  }
  EXPECT_GT(observed, 1000u);
  const MapImage a = dense.ToMapImage(), b = tiled.ToMapImage();
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.origin.x(), b.origin.x());
  EXPECT_EQ(a.origin.y(), b.origin.y());
  EXPECT_EQ(a.cells, b.cells);
}

TEST(TiledOccupancyGrid, EqualsTheDenseGridCellForCellOnRandomScans) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const std::vector<PosedScan> scans = RandomScans(seed, 60, 4.0);
    OccupancyGridOptions o;
    o.min_range = 0.5;
    const OccupancyGrid dense = BuildOccupancyGrid(scans, o);
    const TiledOccupancyGrid tiled = BuildTiledOccupancyGrid(scans, o);
    EXPECT_EQ(tiled.scansInserted(), 60u);
    ExpectSameGrid(dense, tiled);
  }
}

TEST(TiledOccupancyGrid, WithoutBoundsGrowsToNegativeCellsAndMapsTheSame) {
  const std::vector<PosedScan> scans = RandomScans(7, 40, 6.0);
  const OccupancyGrid dense = BuildOccupancyGrid(scans);
  TiledOccupancyGrid tiled;  // cell (0, 0) at the world origin; the walk goes negative
  for (const PosedScan& ps : scans) tiled.InsertScan(ps.T_world_robot, ps.scan);
  const MapImage a = dense.ToMapImage(), b = tiled.ToMapImage();
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_NEAR((a.origin - b.origin).norm(), 0.0, 1e-9);
  EXPECT_EQ(a.cells, b.cells);
}

TEST(TiledOccupancyGrid, EqualsTheDenseGridOnTheShippedOfficeLog) {
  CarmenReader reader(std::string(SLAM2D_SOURCE_DIR) + "/data/office/log.clf.gz");
  std::vector<PosedScan> scans;  // every other scan, to keep the test quick
  for (std::size_t n = 0; auto record = reader.Next();) {
    auto* scan = std::get_if<LaserScan>(&*record);
    if (scan != nullptr && n++ % 2 == 0) scans.push_back({scan->pose, *scan});
  }
  ASSERT_GT(scans.size(), 100u);
  OccupancyGridOptions o;
  o.max_range = 30.0;
  ExpectSameGrid(BuildOccupancyGrid(scans, o), BuildTiledOccupancyGrid(scans, o));
}

TEST(TiledOccupancyGrid, MemoryFollowsTheAreaSeenNotTheBoundingBox) {
  // Two small rooms 2 km apart: the dense grid would span 40,000 x 40,000 cells (12.8 GB).
  std::vector<PosedScan> scans = RandomScans(5, 10, 1.0);
  std::vector<PosedScan> far = RandomScans(6, 10, 1.0);
  for (PosedScan& ps : far) ps.T_world_robot = Pose2(2000.0, 2000.0, 0.0) * ps.T_world_robot;
  scans.insert(scans.end(), far.begin(), far.end());
  OccupancyGridOptions o;
  o.max_bytes = std::size_t{64} << 20;
  EXPECT_THROW(BuildOccupancyGrid(scans, o), Error);
  const TiledOccupancyGrid tiled = BuildTiledOccupancyGrid(scans, o);
  // Each room's 12 m beams stay within a 27 m square: at most 10 x 10 tiles of 3.2 m each.
  EXPECT_LE(tiled.tilesAllocated(), 200u);
  // 8.7 kB a tile, and the tile directory over the 2 km square (3.2 MB).
  EXPECT_LT(tiled.memoryBytes(), std::size_t{6} << 20);
  const PosedScan& f = far.front();
  EXPECT_TRUE(tiled.ObservedAt((f.T_world_robot * f.scan.sensor_offset).translation()));
  EXPECT_LT(tiled.distinctLogOdds(), 1000u);
}

TEST(TiledOccupancyGrid, RefusesTilesBeyondTheMemoryLimit) {
  OccupancyGridOptions o;
  o.max_bytes = 50'000;  // five tiles
  TiledOccupancyGrid grid(o);
  EXPECT_THROW(
      for (const PosedScan& ps : RandomScans(8, 5, 1.0)) grid.InsertScan(ps.T_world_robot, ps.scan),
      Error);
  EXPECT_LE(grid.memoryBytes(), 50'000u + 4096u);
}

TEST(CompactScans, GivesBackEveryReadingBitForBit) {
  std::vector<LaserScan> in;
  LaserScan mm;  // readings of whole millimetres, as logs write them, and "no return" (inf)
  mm.angle_min = -1.5;
  mm.angle_increment = 0.01;
  mm.max_range = 30.0;
  mm.sensor_offset = Pose2(0.2, 0.0, 0.0);
  for (int b = 0; b < 300; ++b) mm.ranges.push_back(static_cast<float>((b * 997 % 30001) / 1000.0));
  mm.ranges[7] = std::numeric_limits<float>::infinity();
  in.push_back(mm);
  LaserScan odd = mm;  // readings no millimetre gives back: kept as floats
  odd.ranges[3] = 1.0f / 3.0f;
  odd.ranges[4] = std::numeric_limits<float>::quiet_NaN();
  in.push_back(odd);
  LaserScan other = mm;  // another geometry
  other.angle_increment = 0.02;
  other.ranges.resize(100);
  other.ranges[9] = 70.0f;  // beyond 16-bit millimetres
  in.push_back(other);
  in.push_back(mm);
  CompactScans store;
  for (const LaserScan& s : in) store.Add(s);
  ASSERT_EQ(store.size(), in.size());
  EXPECT_EQ(store.millimetreScans(), 2u);
  LaserScan out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    store.Get(i, &out);
    ASSERT_EQ(out.ranges.size(), in[i].ranges.size());
    for (std::size_t k = 0; k < out.ranges.size(); ++k) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(out.ranges[k]),
                std::bit_cast<std::uint32_t>(in[i].ranges[k]))
          << "scan " << i << " beam " << k;
    }
    EXPECT_EQ(out.angle_min, in[i].angle_min);
    EXPECT_EQ(out.angle_increment, in[i].angle_increment);
    EXPECT_EQ(out.max_range, in[i].max_range);
    EXPECT_EQ(out.sensor_offset.vector(), in[i].sensor_offset.vector());
  }
  // Two bytes a reading for the millimetre scans (the buffers' spare capacity aside): less
  // than half of what LaserScan copies hold.
  CompactScans many;
  for (int i = 0; i < 1000; ++i) many.Add(mm);
  const std::size_t copies = 1000 * (sizeof(LaserScan) + mm.ranges.size() * sizeof(float));
  EXPECT_LT(many.memoryBytes(), copies / 2);
  EXPECT_GE(many.memoryBytes(), 1000 * mm.ranges.size() * 2);
}

}  // namespace
}  // namespace slam2d
