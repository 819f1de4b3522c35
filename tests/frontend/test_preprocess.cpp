// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "room_world.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/preprocess.h"
#ifdef SLAM2D_TEST_WITH_PCL
#include "pcl_voxel_grid.h"
#endif

namespace slam2d {
namespace {

bool Less(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
}

TEST(VoxelDownsample, CentroidPerVoxelMatchesBruteForce) {
  // Points clustered well inside 0.1 m voxels: expect exactly one centroid per cluster.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> jitter(0.02, 0.08);
  PointCloud2 pts;
  PointCloud2 expected;
  for (int i = -5; i < 5; ++i) {
    for (int j = -3; j < 4; ++j) {
      if ((i + j) % 3 == 0) continue;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      const int n = 1 + (i * i + j) % 4 + 3;
      for (int k = 0; k < n; ++k) {
        pts.emplace_back(i * 0.1 + jitter(rng), j * 0.1 + jitter(rng));
        sum += pts.back();
      }
      expected.push_back(sum / n);
    }
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  auto got = VoxelDownsample(pts, 0.1);
  ASSERT_EQ(got.size(), expected.size());
  std::sort(got.begin(), got.end(), Less);
  std::sort(expected.begin(), expected.end(), Less);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_LT((got[i] - expected[i]).norm(), 1e-12);
}

TEST(VoxelDownsample, SameCentroidsInTheSameOrderAsAnOrderedMapAtEverySize) {
  // The centroids, bit for bit and in (column, row) order, of an ordered map that sums each
  // voxel's points in their input order: small sets, local-map-sized ones, and sets spread
  // over kilometres (many voxels between the points).
  std::mt19937 rng(12);
  for (const auto& [count, extent] : std::vector<std::pair<int, double>>{
           {40, 3.0}, {255, 3.0}, {256, 3.0}, {3000, 25.0}, {3000, 4000.0}, {20000, 60.0}}) {
    std::uniform_real_distribution<double> u(-extent, extent);
    PointCloud2 pts;
    for (int k = 0; k < count; ++k) pts.emplace_back(u(rng) - 0.3 * extent, u(rng));
    for (int k = 0; k < count / 10; ++k) pts.push_back(pts[static_cast<std::size_t>(k * 7)]);
    std::map<std::pair<std::int64_t, std::int64_t>, std::pair<Eigen::Vector2d, int>> voxels;
    for (const Eigen::Vector2d& p : pts) {
      auto& [sum, n] = voxels[{static_cast<std::int64_t>(std::floor(p.x() * (1.0 / 0.05))),
                               static_cast<std::int64_t>(std::floor(p.y() * (1.0 / 0.05)))}];
      if (n == 0) sum = Eigen::Vector2d::Zero();
      sum += p;
      ++n;
    }
    const PointCloud2 got = VoxelDownsample(pts, 0.05);
    ASSERT_EQ(got.size(), voxels.size()) << count << " points over " << extent << " m";
    std::size_t i = 0;
    for (const auto& [key, voxel] : voxels) {
      const Eigen::Vector2d want = voxel.first / static_cast<double>(voxel.second);
      ASSERT_EQ(got[i].x(), want.x()) << count << " points, voxel " << i;
      ASSERT_EQ(got[i].y(), want.y()) << count << " points, voxel " << i;
      ++i;
    }
  }
}

#ifdef SLAM2D_TEST_WITH_PCL
TEST(VoxelDownsample, AgreesWithPclVoxelGrid) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.01, 0.04);
  PointCloud2 pts;
  for (int i = -20; i < 20; ++i) {
    for (int k = 0; k < 3; ++k) pts.emplace_back(i * 0.05 + jitter(rng), 0.3 * i + 0.025);
  }
  PointCloud2 pcl_points = PclVoxelGridDownsample(pts, 0.05);
  auto ours = VoxelDownsample(pts, 0.05);
  ASSERT_EQ(ours.size(), pcl_points.size());
  std::sort(ours.begin(), ours.end(), Less);
  std::sort(pcl_points.begin(), pcl_points.end(), Less);
  for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_LT((ours[i] - pcl_points[i]).norm(), 1e-5);
}
#endif

TEST(VoxelDownsample, BadInput) {
  EXPECT_THROW(VoxelDownsample({{0, 0}}, 0.0), Error);
  EXPECT_THROW(VoxelDownsample({{0, 0}}, std::nan("")), Error);
  EXPECT_THROW(VoxelDownsample({{1e300, 0}}, 0.05), Error);
  EXPECT_TRUE(VoxelDownsample({}, 0.05).empty());
  // Non-finite points are dropped, not averaged in.
  const auto out = VoxelDownsample({{0.01, 0.01}, {std::nan(""), 0.0}}, 0.05);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].allFinite());
}

TEST(RemoveIsolatedPoints, DropsOnlyLonelyPoints) {
  PointCloud2 pts = {{0, 0}, {0.1, 0}, {0.2, 0}, {5, 5}, {9, 9}, {9.05, 9}};
  const auto out = RemoveIsolatedPoints(pts, 0.3, 1);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_TRUE(std::none_of(out.begin(), out.end(), [](const auto& p) { return p.x() == 5.0; }));
  EXPECT_EQ(RemoveIsolatedPoints(pts, 0.3, 2).size(), 3u);
}

TEST(Preprocess, GatesRangesAndMaxRangeReadings) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 0.01;
  scan.max_range = 81.83f;
  scan.ranges = {0.05f, 1.0f, 2.0f, 81.83f, 40.0f, std::nanf(""), -1.0f, 3.0f};
  PreprocessOptions o;
  o.voxel_filter = VoxelFilter::kNone;
  o.max_range = 30.0;
  EXPECT_EQ(Preprocess(scan, o).size(), 3u);  // 1, 2, 3 m
  scan.ranges.assign(180, 81.83f);
  EXPECT_TRUE(Preprocess(scan).empty());
}

TEST(Preprocess, VoxelFilterEvensOutDensity) {
  const auto world = testing::RoomWorld();
  testing::ScanSpec spec;
  spec.beams = 1440;
  spec.angle_increment = 2.0 * std::numbers::pi / 1440;
  const LaserScan scan = testing::RayCastScan(world, Pose2(1.0, 1.0, 0.0), spec);
  PreprocessOptions o;
  o.voxel_filter = VoxelFilter::kNone;
  const auto raw = Preprocess(scan, o);
  o.voxel_filter = VoxelFilter::kGrid2d;
  o.voxel_size = 0.1;
  const auto filtered = Preprocess(scan, o);
  EXPECT_LT(filtered.size(), raw.size() / 2);
  // No two output points share a voxel.
  for (std::size_t i = 0; i < filtered.size(); ++i) {
    for (std::size_t j = i + 1; j < filtered.size(); ++j) {
      const bool same = std::floor(filtered[i].x() / 0.1) == std::floor(filtered[j].x() / 0.1) &&
                        std::floor(filtered[i].y() / 0.1) == std::floor(filtered[j].y() / 0.1);
      ASSERT_FALSE(same);
    }
  }
}

}  // namespace
}  // namespace slam2d
