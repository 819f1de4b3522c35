// SPDX-License-Identifier: MIT
// CompareMaps on hand-made rasters whose answers are counted by hand.
#include <gtest/gtest.h>

#include "slam2d/core/error.h"
#include "slam2d/eval/map_quality.h"

namespace slam2d {
namespace {

/// A free w x h map with one occupied vertical wall at column `wall_col`.
MapImage WallMap(int w, int h, int wall_col, double res, Eigen::Vector2d origin) {
  MapImage m;
  m.resolution = res;
  m.origin = origin;
  m.width = w;
  m.height = h;
  m.cells.assign(static_cast<std::size_t>(w) * h, 0);
  for (int r = 0; r < h; ++r) m.cells[static_cast<std::size_t>(r) * w + wall_col] = 100;
  return m;
}

TEST(MapQuality, IdenticalMapsScorePerfect) {
  const MapImage m = WallMap(10, 10, 4, 0.1, {0, 0});
  const MapQuality q = CompareMaps(m, m);
  EXPECT_DOUBLE_EQ(q.precision, 1.0);
  EXPECT_DOUBLE_EQ(q.recall, 1.0);
  EXPECT_DOUBLE_EQ(q.free_correct, 1.0);
  EXPECT_EQ(q.map_occupied, 10u);
  EXPECT_EQ(q.map_free, 90u);
}

TEST(MapQuality, OneCellShiftIsToleratedTwoCellsIsNot) {
  const MapImage gt = WallMap(10, 10, 4, 0.1, {0, 0});
  const MapQuality q1 = CompareMaps(WallMap(10, 10, 5, 0.1, {0, 0}), gt);
  EXPECT_DOUBLE_EQ(q1.precision, 1.0);
  EXPECT_DOUBLE_EQ(q1.recall, 1.0);
  EXPECT_DOUBLE_EQ(q1.free_correct, 80.0 / 90.0);  // column 4 is free in the map, wall in gt
  const MapQuality q2 = CompareMaps(WallMap(10, 10, 6, 0.1, {0, 0}), gt);
  EXPECT_DOUBLE_EQ(q2.precision, 0.0);
  EXPECT_DOUBLE_EQ(q2.recall, 0.0);
  MapQualityOptions strict;
  strict.tolerance_cells = 0;
  EXPECT_DOUBLE_EQ(CompareMaps(WallMap(10, 10, 5, 0.1, {0, 0}), gt, strict).precision, 0.0);
}

TEST(MapQuality, ComparesThroughWorldCoordinates) {
  // Same wall at x = 0.45 m: in gt column 4 from origin 0, in the map column 9 from -0.5 m and
  // in a 2x finer map column 18 (x = 0.4 .. 0.5 covers fine columns 18, 19).
  const MapImage gt = WallMap(10, 10, 4, 0.1, {0, 0});
  const MapQuality q = CompareMaps(WallMap(20, 14, 9, 0.1, {-0.5, -0.2}), gt);
  EXPECT_DOUBLE_EQ(q.precision, 10.0 / 14.0);  // 4 wall cells lie outside the truth's extent
  EXPECT_DOUBLE_EQ(q.recall, 1.0);
  EXPECT_EQ(q.map_free, 20u * 14u - 14u);
  // Free cells outside the truth's extent are not "correct".
  EXPECT_DOUBLE_EQ(q.free_correct, 90.0 / 266.0);

  MapImage fine = WallMap(20, 20, 8, 0.05, {0, 0});  // x = 0.40 .. 0.45
  for (int r = 0; r < 20; ++r) fine.cells[static_cast<std::size_t>(r) * 20 + 9] = 100;
  const MapQuality qf = CompareMaps(fine, gt);
  EXPECT_DOUBLE_EQ(qf.precision, 1.0);
  EXPECT_DOUBLE_EQ(qf.recall, 1.0);
}

TEST(MapQuality, RecallObservedIgnoresWallsTheMapNeverSaw) {
  const MapImage gt = WallMap(10, 10, 4, 0.1, {0, 0});
  MapImage half = gt;  // rows 5..9 never observed
  for (std::size_t i = 50; i < 100; ++i) half.cells[i] = -1;
  const MapQuality q = CompareMaps(half, gt);
  EXPECT_DOUBLE_EQ(q.precision, 1.0);
  EXPECT_EQ(q.gt_occupied, 10u);
  EXPECT_EQ(q.gt_occupied_observed, 6u);  // row 5 is within one cell of a known row
  EXPECT_DOUBLE_EQ(q.recall, 0.6);        // row 5 is also within one cell of a map wall cell
  EXPECT_DOUBLE_EQ(q.recall_observed, 1.0);
}

TEST(MapQuality, UnknownAndThresholdsAndBadInput) {
  MapImage m = WallMap(4, 1, 0, 0.1, {0, 0});
  m.cells = {-1, 50, 19, 66};  // unknown, unknown (between thresholds), free, occupied
  const MapQuality q = CompareMaps(m, m);
  EXPECT_EQ(q.map_free, 1u);
  EXPECT_EQ(q.map_occupied, 1u);
  MapImage broken = m;
  broken.cells.pop_back();
  EXPECT_THROW(CompareMaps(broken, m), Error);
  MapQualityOptions neg;
  neg.tolerance_cells = -1;
  EXPECT_THROW(CompareMaps(m, m, neg), Error);
}

}  // namespace
}  // namespace slam2d
