// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "room_world.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Scene {
  PointCloud2 target, source;
  Pose2 truth;
};

Scene RoomScene(double noise_std, unsigned seed) {
  const auto world = testing::RoomWorld();
  testing::ScanSpec spec;
  spec.noise_std = noise_std;
  std::mt19937 rng(seed);
  const Pose2 a(3.5, 3.0, 0.3), b(4.6, 3.6, 0.9);
  return {Preprocess(testing::RayCastScan(world, a, spec, &rng)),
          Preprocess(testing::RayCastScan(world, b, spec, &rng)), a.between(b)};
}

TEST(LikelihoodGrid, ValuesFollowTheGaussianAndLevelsBoundFinerOnes) {
  const PointCloud2 target = {{0.0, 0.0}, {1.0, 0.5}};
  LikelihoodGridOptions o;
  o.levels = 4;
  const LikelihoodGrid g = BuildLikelihoodGrid(target, o);
  ASSERT_EQ(g.levels.size(), 4u);
  for (int y = 0; y < g.height; y += 3) {
    for (int x = 0; x < g.width; x += 3) {
      const Eigen::Vector2d c =
          g.origin + (Eigen::Vector2d(x, y) + Eigen::Vector2d::Constant(0.5)) * g.resolution;
      const double d = std::min((c - target[0]).norm(), (c - target[1]).norm());
      const double expected =
          d > 3.0 * o.sigma ? 0.0 : 255.0 * std::exp(-d * d / (2 * o.sigma * o.sigma));
      EXPECT_NEAR(g.At(0, x, y), expected, 0.51) << x << "," << y;
      for (int h = 1; h < 4; ++h) {
        int m = 0;
        for (int dy = 0; dy < (1 << h); ++dy)
          for (int dx = 0; dx < (1 << h); ++dx) m = std::max<int>(m, g.At(0, x + dx, y + dy));
        EXPECT_EQ(g.At(h, x, y), m);
      }
    }
  }
  EXPECT_TRUE(BuildLikelihoodGrid({}).empty());
  EXPECT_THROW(BuildLikelihoodGrid({{std::nan(""), 0.0}}), Error);
  EXPECT_THROW(BuildLikelihoodGrid({{0, 0}, {1000, 0}}), Error);
}

TEST(CorrelativeMatcher, BranchAndBoundEqualsExhaustiveSearch) {
  const Scene s = RoomScene(0.0, 1);
  const Pose2 guess = s.truth * Pose2(0.3, -0.2, 5 * kDeg);
  CorrelativeOptions o;
  o.linear_window = 0.5;
  o.angular_window = 8 * kDeg;
  LikelihoodGridOptions flat;
  flat.levels = 1;  // a single level: every lattice pose is scored exactly
  const CorrelativeResult exhaustive =
      MatchCorrelative(s.source, BuildLikelihoodGrid(s.target, flat), guess, o);
  const CorrelativeResult bnb = MatchCorrelative(s.source, BuildLikelihoodGrid(s.target), guess, o);
  ASSERT_TRUE(exhaustive.found && bnb.found);
  EXPECT_DOUBLE_EQ(bnb.score, exhaustive.score);
  EXPECT_LT(bnb.evaluated * 5, exhaustive.evaluated);
}

TEST(CorrelativeMatcher, RecoversLargeInitialErrors) {
  for (const double noise : {0.0, 0.02}) {
    const Scene s = RoomScene(noise, 2);
    for (const Pose2& d :
         {Pose2(1.5, -1.0, 25 * kDeg), Pose2(-1.2, 1.4, -20 * kDeg), Pose2(0.8, 0.8, 28 * kDeg)}) {
      const Pose2 guess = s.truth * d;
      const CorrelativeResult r = MatchCorrelative(s.source, BuildLikelihoodGrid(s.target), guess);
      ASSERT_TRUE(r.found) << r.message;
      const Pose2 e = s.truth.between(r.T_target_source);
      EXPECT_LT(e.translation().norm(), 0.05)
          << "noise " << noise << " guess " << guess << " got " << r.T_target_source;
      EXPECT_LT(std::abs(e.theta()), 1.0 * kDeg) << r.T_target_source;
      EXPECT_GT(r.hit_fraction, 0.8);
      EXPECT_GT(r.score, 0.5);
    }
  }
}

TEST(CorrelativeMatcher, BadInputFailsWithReason) {
  const Scene s = RoomScene(0.0, 3);
  const LikelihoodGrid grid = BuildLikelihoodGrid(s.target);
  const auto expect_fail = [](const CorrelativeResult& r) {
    EXPECT_FALSE(r.found);
    EXPECT_FALSE(r.message.empty());
  };
  expect_fail(MatchCorrelative({}, grid, Pose2()));
  expect_fail(MatchCorrelative(s.source, LikelihoodGrid{}, Pose2()));
  expect_fail(MatchCorrelative(s.source, grid, Pose2(std::nan(""), 0, 0)));
  // Far outside the target: nothing scores.
  expect_fail(MatchCorrelative(s.source, grid, Pose2(100.0, 0.0, 0.0)));
}

}  // namespace
}  // namespace slam2d
