// SPDX-License-Identifier: MIT
// Alignment, absolute trajectory error and relative pose error (evo_ape / evo_rpe definitions).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "slam2d/core/error.h"
#include "slam2d/eval/alignment.h"
#include "slam2d/eval/trajectory_errors.h"

namespace slam2d {
namespace {

constexpr double kPi = 3.14159265358979323846;

Trajectory Loop(std::size_t n, double t0 = 50.0) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
    t.push_back({t0 + 0.2 * static_cast<double>(i),
                 Pose2(10.0 * std::cos(a), 4.0 * std::sin(2 * a), a + 0.3)});
  }
  return t;
}

// Umeyama 1991 with an SVD, as evo does it: the independent answer for AlignRigid2D.
Pose2 UmeyamaSvd(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& ref) {
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), mr = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    ms += src[i];
    mr += ref[i];
  }
  ms /= static_cast<double>(src.size());
  mr /= static_cast<double>(src.size());
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) S += (ref[i] - mr) * (src[i] - ms).transpose();
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d D = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d UV = svd.matrixU() * svd.matrixV().transpose();
  if (UV.determinant() < 0) D(1, 1) = -1;
  const Eigen::Matrix2d R = svd.matrixU() * D * svd.matrixV().transpose();
  return {mr - R * ms, std::atan2(R(1, 0), R(0, 0))};
}

TEST(Alignment, MatchesSvdUmeyamaOnNoisyPoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-20.0, 20.0), th(-kPi, kPi);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 T(u(rng), u(rng), th(rng));
    std::vector<Eigen::Vector2d> src, ref;
    for (int i = 0; i < 30; ++i) {
      src.emplace_back(u(rng), u(rng));
      ref.push_back(T * src.back() + Eigen::Vector2d(noise(rng), noise(rng)));
    }
    const Pose2 a = AlignRigid2D(src, ref);
    EXPECT_TRUE(a.isApprox(UmeyamaSvd(src, ref), 1e-9)) << a << " vs " << UmeyamaSvd(src, ref);
    // Noise-free points give back T exactly.
    std::vector<Eigen::Vector2d> exact;
    for (const auto& p : src) exact.push_back(T * p);
    EXPECT_TRUE(AlignRigid2D(src, exact).isApprox(T, 1e-9));
  }
  EXPECT_THROW(AlignRigid2D({{0, 0}}, {{1, 1}}), Error);
  EXPECT_THROW(AlignRigid2D({{0, 0}, {1, 0}}, {{1, 1}}), Error);
}

TEST(Ate, IdenticalTrajectoriesGiveZero) {
  const Trajectory gt = Loop(100);
  const AteResult r = ComputeAte(gt, gt);
  EXPECT_EQ(r.pairs.size(), 100u);
  EXPECT_LT(r.translation.max, 1e-9);
  EXPECT_LT(r.rotation.max, 1e-9);
  EXPECT_TRUE(r.T_gt_est.isApprox(Pose2(), 1e-9));
}

TEST(Ate, RigidlyMovedEstimateIsZeroAfterAlignmentAndTheOffsetWithout) {
  const Trajectory gt = Loop(120);
  const Pose2 T_est_gt(3.0, -7.0, 0.8);
  Trajectory est;
  for (const StampedPose& p : gt)
    est.push_back({p.timestamp + 0.004, T_est_gt * p.pose});  // small stamp skew
  const AteResult aligned = ComputeAte(est, gt);
  EXPECT_EQ(aligned.pairs.size(), 120u);
  EXPECT_LT(aligned.translation.rmse, 1e-9);
  EXPECT_LT(aligned.rotation.max, 1e-7);
  EXPECT_TRUE(aligned.T_gt_est.isApprox(T_est_gt.inverse(), 1e-9));

  // A pure shift by (3, 4) without alignment: every pose is exactly 5 m off.
  Trajectory shifted;
  for (const StampedPose& p : gt) shifted.push_back({p.timestamp, Pose2(3.0, 4.0, 0.0) * p.pose});
  const AteResult raw = ComputeAte(shifted, gt, {.align = false});
  EXPECT_NEAR(raw.translation.rmse, 5.0, 1e-12);
  EXPECT_NEAR(raw.translation.min, 5.0, 1e-12);
  EXPECT_NEAR(raw.translation.max, 5.0, 1e-12);
  EXPECT_NEAR(raw.translation.std, 0.0, 1e-9);
  EXPECT_LT(raw.rotation.max, 1e-9);
  // Rotated about the origin by 0.8 rad without alignment: each pose is off by the chord
  // 2 |p| sin(0.4), and the heading by 0.8 rad.
  const AteResult rot = ComputeAte(TransformTrajectory(Pose2(0, 0, 0.8), gt), gt, {.align = false});
  for (std::size_t k = 0; k < rot.pairs.size(); ++k) {
    const double chord =
        2.0 * gt[rot.pairs[k].ground_truth].pose.translation().norm() * std::sin(0.4);
    EXPECT_NEAR(rot.translation_m[k], chord, 1e-9);
    EXPECT_NEAR(rot.rotation_deg[k], 0.8 * 180.0 / kPi, 1e-9);
  }
}

TEST(Ate, AssociationWithinTolerance) {
  const Trajectory gt = Loop(40);
  Trajectory est = gt;
  for (StampedPose& p : est) p.timestamp += 0.02;
  EXPECT_THROW(ComputeAte(est, gt), Error);  // 20 ms apart > 10 ms default
  EXPECT_EQ(ComputeAte(est, gt, {.align = true, .max_dt_s = 0.03}).pairs.size(), 40u);
  // Only every other estimate pose: the shorter one drives the association.
  Trajectory half;
  for (std::size_t i = 0; i < gt.size(); i += 2) half.push_back(gt[i]);
  const auto pairs = AssociateByTimestamp(half, gt, 0.01);
  ASSERT_EQ(pairs.size(), 20u);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].estimate, k);
    EXPECT_EQ(pairs[k].ground_truth, 2 * k);
  }
}

TEST(Rpe, ZeroForIdenticalOrRigidlyMovedAndPairSelectionAsEvo) {
  const Trajectory gt = Loop(10);
  const RpeResult same = ComputeRpe(gt, gt, {.delta = 3});
  EXPECT_EQ(same.index_pairs,
            (std::vector<std::pair<std::size_t, std::size_t>>{{0, 3}, {3, 6}, {6, 9}}));
  EXPECT_LT(same.translation.max, 1e-12);
  EXPECT_EQ(ComputeRpe(gt, gt, {.delta = 3, .all_pairs = true}).index_pairs.size(), 7u);
  const RpeResult moved = ComputeRpe(TransformTrajectory(Pose2(4, 5, 2), gt), gt, {.delta = 1});
  EXPECT_EQ(moved.index_pairs.size(), 9u);
  EXPECT_LT(moved.translation.max, 1e-9);
  EXPECT_LT(moved.rotation.max, 1e-9);
  EXPECT_THROW(ComputeRpe(gt, gt, {.delta = 1.5}), Error);
  EXPECT_THROW(ComputeRpe(gt, gt, {.delta = 0}), Error);
}

TEST(Rpe, MetreDeltaOnAStraightLineWithScaleDrift) {
  // Ground truth moves 0.5 m per pose along x, the estimate 0.55 m: over 1 m of ground-truth
  // path (2 steps) the estimate moves 1.1 m, an error of exactly 0.1 m per pair.
  Trajectory gt, est;
  for (int i = 0; i < 10; ++i) {
    gt.push_back({1.0 * i, Pose2(0.5 * i, 0.0, 0.0)});
    est.push_back({1.0 * i, Pose2(0.55 * i, 0.0, 0.0)});
  }
  const RpeResult r = ComputeRpe(est, gt, {.delta = 1.0, .unit = DeltaUnit::kMeters});
  // evo's ids: where the path since the previous id first reaches 1 m: 2, 4, 6, 8.
  EXPECT_EQ(r.index_pairs,
            (std::vector<std::pair<std::size_t, std::size_t>>{{2, 4}, {4, 6}, {6, 8}}));
  EXPECT_NEAR(r.translation.mean, 0.1, 1e-12);
  EXPECT_NEAR(r.translation.std, 0.0, 1e-12);
  const RpeResult all =
      ComputeRpe(est, gt, {.delta = 1.0, .unit = DeltaUnit::kMeters, .all_pairs = true});
  ASSERT_EQ(all.index_pairs.size(), 8u);  // (0,2) .. (7,9)
  for (const auto& [i, j] : all.index_pairs) EXPECT_EQ(j, i + 2);
  EXPECT_NEAR(all.translation.max, 0.1, 1e-12);
}

}  // namespace
}  // namespace slam2d
