// SPDX-License-Identifier: MIT
// EvaluateLoopClosures on hand-built graphs whose answers are counted by hand.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "slam2d/eval/loop_closure_quality.h"

namespace slam2d {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Edge Closure(int from, int to, const Pose2& measurement,
             const Eigen::Matrix3d& information = Eigen::Matrix3d::Identity()) {
  Edge e;
  e.from = NodeId(from);
  e.to = NodeId(to);
  e.measurement = measurement;
  e.information = information;
  e.kind = EdgeKind::kLoopClosure;
  return e;
}

TEST(LoopClosureQuality, CountsCorrectWrongPartialAndUnscoredClosures) {
  // Ground truth at stamps 0..9 on a curve; nodes 0..4 at stamps 0..4, node 9 outside it.
  Trajectory gt;
  for (int k = 0; k < 10; ++k) gt.push_back({1.0 * k, Pose2(0.5 * k, 0.1 * k * k, 0.2 * k)});
  PoseGraph g;
  for (int k = 0; k < 5; ++k) g.AddNode(NodeId(k), Pose2(), 1.0 * k);
  g.AddNode(NodeId(9), Pose2(), 100.0);
  auto truth = [&](int a, int b) { return gt[a].pose.between(gt[b].pose); };

  // A partial closure as the pipeline stores it: a match covariance (with a translation-
  // heading correlation) plus 1e4 m^2 along the corridor axis w.
  const Eigen::Vector2d w(std::cos(30 * kDeg), std::sin(30 * kDeg)), w_perp(-w.y(), w.x());
  Eigen::Matrix3d cov;
  cov << 0.01, 0.0, 0.0005, 0.0, 0.01, 0.0, 0.0005, 0.0, 1e-4;
  cov.topLeftCorner<2, 2>() += 1e4 * w * w.transpose();
  const Eigen::Matrix3d partial_info = cov.inverse();
  const Eigen::Matrix3d no_x_info = Eigen::Vector3d(0.0, 1e4, 1e4).asDiagonal();

  Edge odometry = Closure(0, 1, truth(0, 1));
  odometry.kind = EdgeKind::kOdometry;  // not a closure: ignored
  g.AddEdge(odometry);
  g.AddEdge(Closure(0, 3, truth(0, 3) * Pose2(0.1, -0.1, 1.0 * kDeg)));       // correct
  g.AddEdge(Closure(1, 4, truth(1, 4) * Pose2(0.5, 0.0, 0.0)));               // 0.5 m off
  g.AddEdge(Closure(0, 2, truth(0, 2) * Pose2(2.0 * w, 0.0), partial_info));  // along w: ok
  g.AddEdge(Closure(1, 3, truth(1, 3) * Pose2(2.0 * w + 0.5 * w_perp, 0.0), partial_info));
  g.AddEdge(Closure(2, 4, truth(2, 4) * Pose2(0.0, 0.0, 5.0 * kDeg)));      // heading off
  g.AddEdge(Closure(2, 9, Pose2()));                                        // unscored
  g.AddEdge(Closure(0, 4, truth(0, 4) * Pose2(5.0, 0.0, 0.0), no_x_info));  // x free: ok

  const LoopClosureQuality q = EvaluateLoopClosures(g, gt);
  EXPECT_EQ(q.closures, 7u) << q;
  EXPECT_EQ(q.scored, 6u);
  EXPECT_EQ(q.unscored, 1u);
  EXPECT_EQ(q.correct, 3u);
  EXPECT_EQ(q.partial, 3u);
  EXPECT_DOUBLE_EQ(q.precision, 0.5);
  ASSERT_EQ(q.incorrect.size(), 3u);
  EXPECT_EQ(q.incorrect[0].from, NodeId(1));
  EXPECT_EQ(q.incorrect[0].to, NodeId(4));
  EXPECT_NEAR(q.incorrect[0].translation_error, 0.5, 1e-9);
  EXPECT_FALSE(q.incorrect[0].partial);
  EXPECT_EQ(q.incorrect[1].to, NodeId(3));  // the partial one, wrong across its axis
  EXPECT_NEAR(q.incorrect[1].translation_error, 0.5, 1e-6);
  EXPECT_TRUE(q.incorrect[1].partial);
  EXPECT_NEAR(q.incorrect[2].translation_error, 0.0, 1e-9);
  EXPECT_NEAR(q.incorrect[2].rotation_error, 5.0 * kDeg, 1e-9);

  // With a huge unconstrained_std the pipeline-style closures are scored in full (2 m off:
  // wrong); the one with no information at all along x stays partial and correct.
  LoopClosureQualityOptions strict;
  strict.unconstrained_std = 1e6;
  const LoopClosureQuality s = EvaluateLoopClosures(g, gt, strict);
  EXPECT_EQ(s.correct, 2u) << s;
  EXPECT_EQ(s.partial, 1u);
}

TEST(LoopClosureQuality, NoClosuresAndNoRevisitsScoreOne) {
  const Trajectory gt = {{0.0, Pose2()}, {1.0, Pose2(1, 0, 0)}};
  PoseGraph g;
  g.AddNode(NodeId(0), Pose2(), 0.0);
  g.AddNode(NodeId(1), Pose2(), 1.0);
  const LoopClosureQuality q = EvaluateLoopClosures(g, gt);
  EXPECT_EQ(q.closures, 0u);
  EXPECT_DOUBLE_EQ(q.precision, 1.0);
  EXPECT_EQ(q.revisits, 0u);
  EXPECT_DOUBLE_EQ(q.keyframe_recall, 1.0);
  EXPECT_DOUBLE_EQ(q.revisit_recall, 1.0);
}

/// Keyframe k of a 4 m square driven counter-clockwise from (0, 0), one every 0.5 m of path
/// starting at 0.25 m (none on a corner), heading along its side.
Pose2 SquarePose(int k) {
  const double s = std::fmod(0.25 + 0.5 * k, 16.0);
  const int side = static_cast<int>(s / 4.0);
  const double u = s - 4.0 * side;
  const Pose2 corners[4] = {{0, 0, 0}, {4, 0, 90 * kDeg}, {4, 4, 180 * kDeg}, {0, 4, -90 * kDeg}};
  return corners[side] * Pose2(u, 0.0, 0.0);
}

TEST(LoopClosureQuality, RecallOnASquareDrivenOneAndAHalfTimes) {
  // 48 keyframes: lap 1 is k = 0..31, then side 1 again (k = 32..39) and side 2 (k = 40..47).
  Trajectory gt;
  PoseGraph g;
  for (int k = 0; k < 48; ++k) {
    gt.push_back({1.0 * k, SquarePose(k)});
    g.AddNode(NodeId(k), Pose2(), 1.0 * k);
  }
  auto truth = [&](int a, int b) { return gt[a].pose.between(gt[b].pose); };
  g.AddEdge(Closure(2, 34, truth(2, 34)));                     // correct, ends on side 1
  g.AddEdge(Closure(12, 44, truth(12, 44) * Pose2(1, 0, 0)));  // wrong: recalls nothing
  // By hand, with headings within 1 rad (so the 90-degree turns are no revisits): in lap 1
  // nothing within 1 m lies 4 m of path back (the square's sides are 4 m) except across the
  // start corner, at 90 degrees. Every keyframe of the second pass (16) revisits its side's
  // lap-1 keyframes. Side 1 and side 2 revisit disjoint sets: two revisits. The closure
  // ending at keyframe 34 recalls keyframes 32..36 (window 2), i.e. 5, and side 1's revisit.
  LoopClosureQualityOptions o;
  o.revisit_max_angle = 1.0;
  const LoopClosureQuality q = EvaluateLoopClosures(g, gt, o);
  EXPECT_EQ(q.correct, 1u) << q;
  EXPECT_EQ(q.revisit_keyframes, 16u);
  EXPECT_EQ(q.recalled_keyframes, 5u);
  EXPECT_DOUBLE_EQ(q.keyframe_recall, 5.0 / 16.0);
  EXPECT_EQ(q.revisits, 2u);
  EXPECT_EQ(q.recalled_revisits, 1u);
  EXPECT_DOUBLE_EQ(q.revisit_recall, 0.5);

  o.recall_window = 0;
  EXPECT_EQ(EvaluateLoopClosures(g, gt, o).recalled_keyframes, 1u);
  // Path is summed over the keyframes: a lap is 4 x (7 x 0.5 m + a 0.35 m corner chord) =
  // 15.4 m, and a revisited keyframe is at most 1 m further back, so at 17 m nothing revisits.
  o.min_path_distance = 17.0;
  EXPECT_EQ(EvaluateLoopClosures(g, gt, o).revisit_keyframes, 0u);
}

}  // namespace
}  // namespace slam2d
