// SPDX-License-Identifier: MIT
// Relations metric (Kümmerle et al. 2009, Cartographer's definition), statistics, pose lookup.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "slam2d/core/pose_lookup.h"
#include "slam2d/eval/error_statistics.h"
#include "slam2d/eval/metrics.h"

namespace slam2d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

Trajectory RandomWalk(std::size_t n, unsigned seed, double t0 = 1000.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.3), turn(0.0, 0.2);
  Trajectory t;
  Pose2 p;
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back({t0 + 0.1 * static_cast<double>(i), p});
    p = p * Pose2(0.3 + step(rng), step(rng) * 0.1, turn(rng));
  }
  return t;
}

TEST(ErrorStatistics, HandComputedValues) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  const ErrorStatistics s = ComputeErrorStatistics(v);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population (numpy) std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(ComputeErrorStatistics({5.0, 1.0, 3.0}).median, 3.0);
  const MeanStd m = MeanAndSampleStd(v);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std, std::sqrt(5.0 / 3.0));  // sample (n - 1) std, as Cartographer
  EXPECT_EQ(MeanAndSampleStd({7.0}).std, 0.0);
  EXPECT_EQ(ComputeErrorStatistics({}).count, 0u);
}

TEST(PoseLookup, ExactMatchOnUnsortedStampsAndInterpolation) {
  Trajectory t = RandomWalk(200, 1);
  // Make the stamps non-monotonic like intel.clf: swap some neighbours' stamps.
  for (std::size_t i = 5; i + 1 < t.size(); i += 17) std::swap(t[i].timestamp, t[i + 1].timestamp);
  const PoseLookup lookup(t);
  for (const StampedPose& p : t) {
    ASSERT_TRUE(lookup.HasExact(p.timestamp));
    EXPECT_TRUE(lookup.At(p.timestamp)->isApprox(p.pose, 0.0));
  }
  // Halfway between two stamps that are neighbours after sorting.
  const Trajectory two{{10.0, Pose2(0.0, 0.0, kPi - 0.1)}, {12.0, Pose2(2.0, 4.0, -kPi + 0.1)}};
  const PoseLookup l2(two);
  const auto mid = l2.At(11.0);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->x(), 1.0, 1e-12);
  EXPECT_NEAR(mid->y(), 2.0, 1e-12);
  EXPECT_NEAR(std::abs(mid->theta()), kPi, 1e-12);
  EXPECT_FALSE(l2.At(9.9));
  EXPECT_FALSE(l2.At(12.1));
  EXPECT_FALSE(l2.At(11.0, 1.0));  // gap of 2 s exceeds max_gap
  EXPECT_FALSE(l2.At(std::nan("")));
}

TEST(RelationsMetric, HandComputedThreeRelations) {
  const Trajectory est{{0.0, Pose2(0, 0, 0)}, {1.0, Pose2(1, 0, 0)}, {2.0, Pose2(1, 1, kPi / 2)}};
  const std::vector<Relation> rel{
      {0.0, 1.0, Pose2(1.0, 0.0, 0.0)},      // matches exactly: E = identity
      {1.0, 2.0, Pose2(0.0, 1.5, kPi / 2)},  // estimate (0, 1, pi/2): E = (0, -0.5, 0)
      {0.0, 2.0,
       Pose2(1.0, 1.0, kPi / 2 + 0.2)}  // estimate (1, 1, pi/2): E = (1,1) - R(-0.2)(1,1), -0.2
  };
  const RelationsMetric m = ComputeRelationsMetric(est, rel);
  ASSERT_EQ(m.count, 3u);
  ASSERT_EQ(m.scored, 3u);
  EXPECT_EQ(m.outside, 0u);
  EXPECT_EQ(m.interpolated, 0u);
  // |(1,1) - R(-0.2)(1,1)| is the chord of a 0.2 rad arc of radius sqrt(2): 2 sqrt(2) sin(0.1).
  const double chord = 2.0 * std::sqrt(2.0) * std::sin(0.1);
  const double t[3] = {0.0, 0.5, chord};
  const double r[3] = {0.0, 0.0, 0.2 * kDeg};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.errors[i].translation_m, t[i], 1e-12) << i;
    EXPECT_NEAR(m.errors[i].rotation_rad * kDeg, r[i], 1e-10) << i;
  }
  const double t_mean = (0.5 + chord) / 3.0;
  const double t_std = std::sqrt(
      (t_mean * t_mean + (0.5 - t_mean) * (0.5 - t_mean) + (chord - t_mean) * (chord - t_mean)) /
      2.0);
  EXPECT_NEAR(m.translation_abs_m.mean, t_mean, 1e-12);
  EXPECT_NEAR(m.translation_abs_m.std, t_std, 1e-12);
  EXPECT_NEAR(m.translation_sq_m2.mean, (0.25 + chord * chord) / 3.0, 1e-12);
  const double r_mean = 0.2 * kDeg / 3.0;
  EXPECT_NEAR(m.rotation_abs_deg.mean, r_mean, 1e-10);
  EXPECT_NEAR(m.rotation_abs_deg.std, std::sqrt((2 * r_mean * r_mean + 4 * r_mean * r_mean) / 2.0),
              1e-10);
  EXPECT_NEAR(m.rotation_sq_deg2.mean, std::pow(0.2 * kDeg, 2) / 3.0, 1e-9);
}

TEST(RelationsMetric, IdenticalAndSelfGeneratedRelationsScoreZero) {
  Trajectory t = RandomWalk(500, 7);
  std::swap(t[100].timestamp, t[101].timestamp);  // non-monotonic, as in intel.clf
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> pick(0, t.size() - 1);
  std::vector<std::pair<double, double>> stamps;
  for (int i = 0; i < 300; ++i) stamps.emplace_back(t[pick(rng)].timestamp, t[pick(rng)].timestamp);
  stamps.emplace_back(1000.05, 1020.37);  // interpolated endpoints
  const std::vector<Relation> rel = RelationsFromTrajectory(t, stamps);
  ASSERT_EQ(rel.size(), stamps.size());
  const RelationsMetric m = ComputeRelationsMetric(t, rel);
  EXPECT_EQ(m.scored, rel.size());
  EXPECT_EQ(m.interpolated, 1u);
  EXPECT_LT(m.translation_abs_m.mean, 1e-9);
  EXPECT_LT(m.rotation_abs_deg.mean, 1e-9);
  // A rigidly moved copy of the trajectory has the same relative motions.
  const Pose2 T(5.0, -3.0, 1.0);
  Trajectory moved = t;
  for (StampedPose& p : moved) p.pose = T * p.pose;
  const RelationsMetric mm = ComputeRelationsMetric(moved, rel);
  EXPECT_LT(mm.translation_abs_m.mean, 1e-9);
  EXPECT_LT(mm.rotation_abs_deg.mean, 1e-9);
}

TEST(RelationsMetric, RelationsOutsideTheTrajectoryAreCountedAndSkipped) {
  const Trajectory t = RandomWalk(50, 2);  // stamps 1000.0 .. 1004.9
  std::vector<Relation> rel = RelationsFromTrajectory(t, {{1000.0, 1001.0}, {1002.0, 1003.0}});
  rel.push_back({999.0, 1001.0, Pose2()});
  rel.push_back({1001.0, 1010.0, Pose2()});
  const RelationsMetric m = ComputeRelationsMetric(t, rel);
  EXPECT_EQ(m.count, 4u);
  EXPECT_EQ(m.scored, 2u);
  EXPECT_EQ(m.outside, 2u);
  EXPECT_EQ(m.outside_indices, (std::vector<std::size_t>{2, 3}));
  EXPECT_LT(m.translation_abs_m.mean, 1e-12);
  // A gap limit smaller than the 0.1 s spacing turns interpolated stamps into "outside".
  const RelationsMetric g =
      ComputeRelationsMetric(t, {{1000.05, 1001.0, Pose2()}}, {.max_gap_s = 0.05});
  EXPECT_EQ(g.outside, 1u);
}

}  // namespace
}  // namespace slam2d
