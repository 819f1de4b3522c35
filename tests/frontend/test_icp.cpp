// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "room_world.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double TranslationError(const Pose2& a, const Pose2& b) {
  return (a.translation() - b.translation()).norm();
}
double RotationError(const Pose2& a, const Pose2& b) {
  return std::abs(NormalizeAngle(a.theta() - b.theta()));
}

TEST(IcpSteps, SolveRigidRecoversExactTransform) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  PointCloud2 source, target;
  const Pose2 truth(0.7, -0.4, 0.6);
  std::vector<Correspondence> pairs;
  for (std::uint32_t i = 0; i < 30; ++i) {
    source.emplace_back(u(rng), u(rng));
    target.push_back(truth * source.back());
    pairs.push_back({i, i, 0.0});
  }
  const Pose2 guess(0.1, 0.2, -0.3);
  const Pose2 step =
      SolveRigid(AccumulatePairs(source, target, guess, pairs, IcpKernel::kNone, 1.0));
  EXPECT_TRUE((step * guess).isApprox(truth, 1e-12)) << step * guess;
}

TEST(IcpSteps, CorrespondencesEqualBruteForceWithinGate) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  PointCloud2 source, target;
  for (int i = 0; i < 200; ++i) source.emplace_back(u(rng), u(rng));
  for (int i = 0; i < 150; ++i) target.emplace_back(u(rng), u(rng));
  const KdTree2 tree(target);
  const Pose2 T(0.2, 0.1, 0.3);
  const auto pairs = FindCorrespondences(source, tree, T, 0.2);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    double best = 1e9;
    for (const auto& t : target) best = std::min(best, (T * source[i] - t).squaredNorm());
    if (best < 0.04) ++expected;
  }
  EXPECT_EQ(pairs.size(), expected);
  for (const auto& c : pairs) {
    EXPECT_NEAR((T * source[c.source] - target[c.target]).squaredNorm(), c.distance_sq, 1e-12);
  }
  const auto trimmed = TrimCorrespondences(pairs, 0.5);
  EXPECT_EQ(trimmed.size(), (pairs.size() + 1) / 2);
}

/// `n` points drawn uniformly from the 8 m square around the origin, x then y.
PointCloud2 UniformCloud(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  PointCloud2 cloud;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng);
    cloud.emplace_back(x, u(rng));
  }
  return cloud;
}

/// The same pairs, in the same order, with the same distances.
void ExpectSamePairs(const std::vector<Correspondence>& got,
                     const std::vector<Correspondence>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].source, expected[i].source) << "pair " << i;
    EXPECT_EQ(got[i].target, expected[i].target) << "pair " << i;
    EXPECT_EQ(got[i].distance_sq, expected[i].distance_sq) << "pair " << i;
  }
}

TEST(IcpSteps, CachedCorrespondenceSearchEqualsFindCorrespondences) {
  // A sequence of poses converging on the truth with a shrinking gate, as in Align, plus a
  // jump back out and a wider gate: the cached search must give exactly the same pairs.
  std::mt19937 rng(8);
  const PointCloud2 target = UniformCloud(rng, 300), source = UniformCloud(rng, 200);
  const KdTree2 tree(target);
  CorrespondenceSearch search(source, tree);
  std::vector<std::pair<Pose2, double>> steps;
  for (int k = 0; k < 12; ++k) {
    const double s = std::pow(0.5, k);
    steps.emplace_back(Pose2(0.2 * s, -0.1 * s, 0.05 * s), std::max(0.05, 0.5 * s));
  }
  steps.emplace_back(Pose2(0.3, 0.3, 0.1), 0.05);
  steps.emplace_back(Pose2(0.3, 0.3, 0.1), 0.8);
  steps.emplace_back(Pose2(0.3001, 0.3, 0.1), 0.8);
  for (const auto& [T, gate] : steps) {
    ExpectSamePairs(search.Find(T, gate), FindCorrespondences(source, tree, T, gate));
  }
  // The point of it: later iterations barely move the points, and most are not searched again.
  EXPECT_LT(search.searches(), steps.size() * source.size() / 2);
}

TEST(IcpSteps, CachedSearchOnWallsEqualsBruteForceOverSmallMoves) {
  // Walls sampled every 5 cm, as a local map is, and a scan of them that creeps by up to a
  // few centimetres a step with gates from 5 cm to 0.5 m: each pair must be the brute-force
  // nearest, and most steps must answer from the kept neighbours without a search.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  PointCloud2 target;
  for (int i = 0; i < 160; ++i) {
    target.emplace_back(-4.0 + 0.05 * i + jitter(rng), -2.0 + jitter(rng));
    target.emplace_back(-4.0 + 0.05 * i + jitter(rng), 1.5 + jitter(rng));
    if (i < 70) target.emplace_back(3.9 + jitter(rng), -2.0 + 0.05 * i + jitter(rng));
  }
  PointCloud2 source;
  std::uniform_real_distribution<double> along(-3.8, 3.6);
  for (int i = 0; i < 150; ++i) {
    source.emplace_back(along(rng), (i % 3 == 0 ? 1.45 : -1.95) + jitter(rng));
    if (i % 4 == 0) source.emplace_back(3.85 + jitter(rng), 0.9 * along(rng) / 3.8 - 0.3);
  }
  const KdTree2 tree(target);
  CorrespondenceSearch search(source, tree);
  std::uniform_real_distribution<double> step(-0.02, 0.02), turn(-0.004, 0.004);
  std::uniform_real_distribution<double> gate(0.05, 0.5);
  Pose2 T(0.1, -0.05, 0.02);
  const int steps = 60;
  for (int k = 0; k < steps; ++k) {
    T = Pose2(step(rng), step(rng), turn(rng)) * T;
    const double g = k % 10 == 0 ? 0.5 : gate(rng);
    const std::vector<Correspondence> got = search.Find(T, g);
    std::size_t n = 0;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const Eigen::Vector2d q = T * source[i];
      std::size_t best = 0;
      double best_sq = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < target.size(); ++j) {
        const double d = (q - target[j]).squaredNorm();
        if (d < best_sq) best_sq = d, best = j;
      }
      if (best_sq >= g * g) continue;
      ASSERT_LT(n, got.size()) << "step " << k;
      EXPECT_EQ(got[n].source, i) << "step " << k;
      EXPECT_EQ(got[n].target, best) << "step " << k << " point " << i;
      EXPECT_NEAR(got[n].distance_sq, best_sq, 1e-15);
      ++n;
    }
    EXPECT_EQ(n, got.size()) << "step " << k;
  }
  EXPECT_LT(search.searches(), steps * source.size() / 3);
}

TEST(IcpSteps, CachedSearchKeepsWhatItFoundForTheKeptPoints) {
  // A scan's search, then some of its points dropped (as moved points are): the pairs of the
  // kept points are FindCorrespondences', and the kept points are not searched again.
  std::mt19937 rng(3);
  const PointCloud2 target = UniformCloud(rng, 400), source = UniformCloud(rng, 120);
  const KdTree2 tree(target);
  CorrespondenceSearch search(source, tree);
  const Pose2 T(0.05, -0.02, 0.01);
  search.Find(T, 0.5);
  const std::size_t searched = search.searches();
  std::vector<std::uint8_t> dropped(source.size(), 0);
  PointCloud2 kept;
  for (std::size_t i = 0; i < source.size(); ++i) {
    dropped[i] = i % 3 == 1;
    if (!dropped[i]) kept.push_back(source[i]);
  }
  EXPECT_THROW(search.KeepOnly(kept, std::vector<std::uint8_t>(5, 0)), Error);
  search.KeepOnly(kept, dropped);
  EXPECT_TRUE(search.Serves(kept, tree));
  ExpectSamePairs(search.Find(T, 0.5), FindCorrespondences(kept, tree, T, 0.5));
  EXPECT_EQ(search.searches(), searched);  // all answered from what was found before
}

TEST(IcpSteps, EstimateNormalOfALineAndNoneForABlob) {
  PointCloud2 pts;
  for (int i = 0; i < 20; ++i)
    pts.emplace_back(0.05 * i, 0.5 + 0.05 * i * std::tan(0.4));  // slope 0.4 rad
  for (int i = 0; i < 5; ++i)
    pts.emplace_back(5.0 + 0.01 * (i % 2), 5.0 + 0.01 * (i / 2));  // tiny blob
  const KdTree2 tree(pts);
  const Eigen::Vector2d n = EstimateNormal(tree, 10, 6, 0.3);
  EXPECT_NEAR(std::abs(n.dot(Eigen::Vector2d(-std::sin(0.4), std::cos(0.4)))), 1.0, 1e-9)
      << n.transpose();
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_TRUE(EstimateNormal(tree, 22, 6, 0.3).isZero());
}

struct RoomCase {
  Pose2 T_world_target{3.5, 3.0, 0.3};
  Pose2 T_world_source{4.1, 3.3, 0.55};
};

PointCloud2 ScanPoints(const testing::World& world, const Pose2& pose,
                       const testing::ScanSpec& spec, std::mt19937* rng = nullptr) {
  return Preprocess(testing::RayCastScan(world, pose, spec, rng));
}

const std::vector<Pose2>& Perturbations() {
  static const std::vector<Pose2> p = {{0.0, 0.0, 0.0},           {0.5, 0.0, 0.0},
                                       {0.0, -0.5, 0.0},          {0.0, 0.0, 20 * kDeg},
                                       {0.0, 0.0, -20 * kDeg},    {0.3, -0.3, 10 * kDeg},
                                       {-0.35, 0.35, -15 * kDeg}, {0.25, 0.4, 20 * kDeg}};
  return p;
}

void ExpectAlignsFromPerturbedGuesses(const PointCloud2& source, const PointCloud2& target,
                                      const Pose2& truth, double tol_m, double tol_rad,
                                      const IcpOptions& options) {
  const KdTree2 tree(target);
  for (const Pose2& d : Perturbations()) {
    const Pose2 guess = truth * d;
    const IcpResult r = Align(source, tree, guess, options);
    EXPECT_TRUE(r.converged) << r << " guess " << guess;
    EXPECT_LT(TranslationError(r.T_target_source, truth), tol_m) << r << " guess " << guess;
    EXPECT_LT(RotationError(r.T_target_source, truth), tol_rad) << r << " guess " << guess;
    EXPECT_GT(r.inlier_ratio, 0.8) << r;
    EXPECT_FALSE(r.degeneracy.degenerate) << r;
  }
}

IcpOptions WideGate() {
  IcpOptions o;
  o.max_correspondence_distance = 1.0;  // 20 deg moves points 5 m away by 1.7 m
  o.max_iterations = 100;               // point-to-point converges linearly from 20 deg
  return o;
}

TEST(IcpAlign, NoiseFreeRoomForwardAndInverse) {
  const auto world = testing::RoomWorld();
  const RoomCase c;
  const auto target = ScanPoints(world, c.T_world_target, {});
  const auto source = ScanPoints(world, c.T_world_source, {});
  const Pose2 truth = c.T_world_target.between(c.T_world_source);
  ExpectAlignsFromPerturbedGuesses(source, target, truth, 0.01, 0.2 * kDeg, WideGate());
  ExpectAlignsFromPerturbedGuesses(target, source, truth.inverse(), 0.01, 0.2 * kDeg, WideGate());
}

TEST(IcpAlign, NoisyRoomWithOutliers) {
  const auto world = testing::RoomWorld();
  const RoomCase c;
  testing::ScanSpec spec;
  spec.noise_std = 0.01;
  spec.outlier_rate = 0.05;
  std::mt19937 rng(11);
  const auto target = ScanPoints(world, c.T_world_target, spec, &rng);
  const auto source = ScanPoints(world, c.T_world_source, spec, &rng);
  const Pose2 truth = c.T_world_target.between(c.T_world_source);
  IcpOptions o = WideGate();
  ExpectAlignsFromPerturbedGuesses(source, target, truth, 0.03, 0.5 * kDeg, o);
  ExpectAlignsFromPerturbedGuesses(target, source, truth.inverse(), 0.03, 0.5 * kDeg, o);
}

TEST(IcpAlign, InformationReflectsNoise) {
  // Point-to-line residual std: noise-free matches hit the floor, noisy ones lower the information.
  const auto world = testing::RoomWorld();
  const RoomCase c;
  const Pose2 truth = c.T_world_target.between(c.T_world_source);
  const auto target = ScanPoints(world, c.T_world_target, {});
  const auto source = ScanPoints(world, c.T_world_source, {});
  const IcpResult clean = Align(source, KdTree2(target), truth);
  testing::ScanSpec spec;
  spec.noise_std = 0.03;
  std::mt19937 rng(12);
  const auto noisy_t = ScanPoints(world, c.T_world_target, spec, &rng);
  const auto noisy_s = ScanPoints(world, c.T_world_source, spec, &rng);
  const IcpResult noisy = Align(noisy_s, KdTree2(noisy_t), truth);
  ASSERT_TRUE(clean.converged && noisy.converged) << clean << noisy;
  EXPECT_GT(clean.information.trace(), 4.0 * noisy.information.trace());
  // Symmetric positive definite.
  EXPECT_TRUE(clean.information.isApprox(clean.information.transpose()));
  EXPECT_GT(clean.degeneracy.min_eigenvalue, 0.0);
  EXPECT_LT(clean.degeneracy.translation_ratio, 10.0);
}

TEST(IcpAlign, CorridorIsDegenerateAlongItsAxis) {
  const auto world = testing::CorridorWorld();
  testing::ScanSpec spec;
  spec.max_range = 8.0;  // the corridor's ends stay out of sight
  const Pose2 T_world_target(0.0, 0.0, 0.0);
  const Pose2 T_world_source(0.4, 0.2, 0.15);
  const auto target = ScanPoints(world, T_world_target, spec);
  const auto source = ScanPoints(world, T_world_source, spec);
  const Pose2 truth = T_world_target.between(T_world_source);
  const IcpResult r = Align(source, KdTree2(target), truth * Pose2(0.0, 0.05, 0.02));
  ASSERT_TRUE(r.converged) << r;
  // Across the corridor and in heading the match is exact.
  const Eigen::Vector2d err_world = r.T_target_source.translation() - truth.translation();
  EXPECT_LT(std::abs(err_world.y()), 0.01) << r;
  EXPECT_LT(RotationError(r.T_target_source, truth), 0.2 * kDeg) << r;
  EXPECT_TRUE(r.degeneracy.degenerate) << "ratio " << r.degeneracy.translation_ratio;
  // Weakest direction (source frame) is the corridor axis x_world rotated into the source frame.
  const Eigen::Vector2d axis_source =
      r.T_target_source.rotation().transpose() * Eigen::Vector2d::UnitX();
  EXPECT_GT(std::abs(r.degeneracy.weakest_translation.dot(axis_source)), 0.99)
      << r.degeneracy.weakest_translation.transpose();
  EXPECT_GT(r.degeneracy.weakest_translation_std, 10.0 * std::sqrt(1.0 / r.information(2, 2)));
}

TEST(IcpAlign, BadInputFailsWithReason) {
  const auto world = testing::RoomWorld();
  const auto target = ScanPoints(world, {3.0, 3.0, 0.0}, {});
  const KdTree2 tree(target);
  const auto expect_fail = [](const IcpResult& r, IcpStatus status) {
    EXPECT_EQ(r.status, status) << r;
    EXPECT_FALSE(r.converged);
    EXPECT_FALSE(r.message.empty());
  };
  expect_fail(Align({}, tree, Pose2()), IcpStatus::kTooFewPoints);
  expect_fail(Align({{1.0, 2.0}}, tree, Pose2()), IcpStatus::kTooFewPoints);
  expect_fail(Align(target, KdTree2(PointCloud2{}), Pose2()), IcpStatus::kTooFewPoints);
  expect_fail(Align(target, KdTree2(PointCloud2{{0.0, 0.0}}), Pose2()), IcpStatus::kTooFewPoints);
  const double nan = std::nan("");
  expect_fail(Align(target, tree, Pose2(nan, 0.0, 0.0)), IcpStatus::kInvalidGuess);
  expect_fail(Align(target, tree, Pose2(0.0, 0.0, nan)), IcpStatus::kInvalidGuess);
  PointCloud2 with_nan = target;
  with_nan[3].x() = nan;
  expect_fail(Align(with_nan, tree, Pose2()), IcpStatus::kTooFewPoints);
  // All readings "no return": nothing to match.
  LaserScan all_max;
  all_max.angle_increment = 0.01;
  all_max.max_range = 81.83;
  all_max.ranges.assign(180, 81.83f);
  expect_fail(Align(Preprocess(all_max), tree, Pose2()), IcpStatus::kTooFewPoints);
  // A guess 50 m off has no correspondences.
  expect_fail(Align(target, tree, Pose2(50.0, 0.0, 0.0)), IcpStatus::kTooFewCorrespondences);
  IcpOptions bad;
  bad.max_iterations = 0;
  expect_fail(Align(target, tree, Pose2(), bad), IcpStatus::kInvalidGuess);
}

TEST(IcpAlign, IdenticalScansGiveIdentity) {
  const auto world = testing::RoomWorld();
  const auto pts = ScanPoints(world, {5.0, 4.0, 1.0}, {});
  const IcpResult r = Align(pts, KdTree2(pts), Pose2(0.01, -0.01, 0.004));
  ASSERT_TRUE(r.converged) << r;
  EXPECT_TRUE(r.T_target_source.isApprox(Pose2(), 1e-6)) << r;
  EXPECT_DOUBLE_EQ(r.inlier_ratio, 1.0);
  EXPECT_LT(r.rmse, 1e-6);
}

}  // namespace
}  // namespace slam2d
