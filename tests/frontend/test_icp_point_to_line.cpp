// SPDX-License-Identifier: MIT
// The point-to-line polish of an ICP pose against exact geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "slam2d/frontend/icp.h"

namespace slam2d {
namespace {

/// Points every `spacing` m along the segment a-b, the first `offset` m from a.
void Sample(PointCloud2& out, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double spacing,
            double offset) {
  const double length = (b - a).norm();
  const Eigen::Vector2d u = (b - a) / length;
  for (double s = offset; s <= length + 1e-9; s += spacing) out.push_back(a + s * u);
}

/// A 6 x 4 m room with a 1.5 m inner wall (it breaks the room's symmetry), sampled
/// every 10 cm starting `offset` m from each corner, in the frame T_world_frame.
PointCloud2 Room(double offset, const Pose2& T_world_frame) {
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls = {
      {{0, 0}, {6, 0}}, {{6, 0}, {6, 4}}, {{6, 4}, {0, 4}}, {{0, 4}, {0, 0}}, {{2, 1}, {3.5, 1}}};
  PointCloud2 world;
  for (const auto& [a, b] : walls) Sample(world, a, b, 0.1, offset);
  PointCloud2 out;
  const Pose2 T_frame_world = T_world_frame.inverse();
  for (const auto& p : world) out.push_back(T_frame_world * p);
  return out;
}

double TranslationError(const Pose2& a, const Pose2& b) {
  return (a.translation() - b.translation()).norm();
}

/// Source and target sample the same walls 5 cm apart along them: no source point has a
/// target point at its true place, which biases point-to-point but not point-to-line.
struct InterleavedRoom {
  Pose2 T_world_target{2.9, 2.1, 0.1}, T_world_source{3.2, 1.9, 0.25};
  PointCloud2 target = Room(0.0, T_world_target);
  PointCloud2 source = Room(0.05, T_world_source);
  Pose2 truth = T_world_target.between(T_world_source);
};

TEST(PointToLine, RecoversThePoseWherePointToPointIsBiasedBySampling) {
  const InterleavedRoom room;
  const PointCloud2& source = room.source;
  const Pose2& truth = room.truth;
  const KdTree2 tree(room.target);
  IcpOptions o;
  const IcpResult p2p = Align(source, tree, truth * Pose2(0.1, -0.05, 0.03), o);
  ASSERT_TRUE(p2p.converged) << p2p;
  o.point_to_point_weight = 0.0;
  const Pose2 pure = RefinePointToLine(source, tree, p2p.T_target_source, 0.2, 20, o);
  EXPECT_LT(TranslationError(pure, truth), 2e-4)
      << "p2p error " << TranslationError(p2p.T_target_source, truth);
  // Heading: the normals of samples next to a corner lean a little towards the other wall.
  EXPECT_LT(std::abs(NormalizeAngle(pure.theta() - truth.theta())), 5e-4)
      << "p2p " << std::abs(NormalizeAngle(p2p.T_target_source.theta() - truth.theta()));
  EXPECT_LT(TranslationError(pure, truth), 0.2 * TranslationError(p2p.T_target_source, truth));
  std::printf("translation error: point-to-point %.2e m, point-to-line %.2e m\n",
              TranslationError(p2p.T_target_source, truth), TranslationError(pure, truth));
  // With the point-to-point term the answer lies between the two, nearer point-to-line.
  o.point_to_point_weight = 0.3;
  const Pose2 mixed = RefinePointToLine(source, tree, p2p.T_target_source, 0.2, 20, o);
  EXPECT_LT(TranslationError(mixed, truth), 0.5 * TranslationError(p2p.T_target_source, truth));
}

TEST(PointToLine, AlignPolishesItsConvergedPose) {
  const InterleavedRoom room;
  const PointCloud2& source = room.source;
  const Pose2& truth = room.truth;
  const KdTree2 tree(room.target);
  IcpOptions o;
  const IcpResult plain = Align(source, tree, truth, o);
  o.point_to_line_iterations = 10;
  const IcpResult polished = Align(source, tree, truth, o);
  ASSERT_TRUE(plain.converged && polished.converged) << plain << polished;
  EXPECT_LT(TranslationError(polished.T_target_source, truth),
            0.5 * TranslationError(plain.T_target_source, truth));
  EXPECT_GT(polished.inlier_ratio, 0.95);
  EXPECT_LT(polished.rmse, 0.06);  // point-to-point RMSE: half the 10 cm sample spacing at most
}

TEST(PolishAgain, ReachesWhatAlignWithTheLighterWeightReachesAndScoresItThere) {
  const InterleavedRoom room;
  const KdTree2 tree(room.target);
  const Pose2 guess = room.truth * Pose2(0.08, -0.04, 0.02);
  IcpOptions heavy;
  heavy.point_to_line_iterations = 10;
  heavy.point_to_point_weight = 0.3;
  IcpOptions light = heavy;
  light.point_to_point_weight = 0.05;
  const IcpResult first = Align(room.source, tree, guess, heavy);
  const IcpResult direct = Align(room.source, tree, guess, light);
  ASSERT_TRUE(first.converged && direct.converged) << first << direct;
  const IcpResult again = PolishAgain(room.source, tree, first, 0.05, heavy);
  ASSERT_TRUE(again.converged) << again;
  // The same minimum by two routes (both polishes stop on steps below 1e-4).
  EXPECT_LT(TranslationError(again.T_target_source, direct.T_target_source), 3e-4);
  EXPECT_LT(std::abs(NormalizeAngle(again.T_target_source.theta() - direct.T_target_source.theta())), 3e-4);
  // Lighter is nearer the truth here: the samples interleave along every wall.
  EXPECT_LT(TranslationError(again.T_target_source, room.truth),
            TranslationError(first.T_target_source, room.truth));
  std::printf("again - direct %.1e m; error to truth: weight 0.3 %.2e m, again %.2e m\n",
              TranslationError(again.T_target_source, direct.T_target_source),
              TranslationError(first.T_target_source, room.truth),
              TranslationError(again.T_target_source, room.truth));
  // Scored at its own pose: the match Align reports there.
  EXPECT_NEAR(again.rmse, direct.rmse, 1e-3);
  EXPECT_EQ(again.inliers, direct.inliers);
  EXPECT_LT((again.information - direct.information).norm(), 0.01 * direct.information.norm());
}

TEST(PolishAgain, LeavesAMatchThatDidNotConverge) {
  const InterleavedRoom room;
  const KdTree2 tree(room.target);
  IcpOptions o;
  o.point_to_line_iterations = 10;
  o.max_iterations = 1;  // stops before converging: kMaxIterations, no polish
  const IcpResult r = Align(room.source, tree, room.truth * Pose2(0.2, 0.1, 0.05), o);
  ASSERT_EQ(r.status, IcpStatus::kMaxIterations) << r;
  const IcpResult again = PolishAgain(room.source, tree, r, 0.0, o);
  EXPECT_EQ(again.T_target_source.vector(), r.T_target_source.vector());
  EXPECT_EQ(again.rmse, r.rmse);
}

TEST(PointToLine, HoldsTheCorridorAxisWherePointToLineSeesNothing) {
  // Two parallel 30 m walls: point-to-line has no information along them. The polish must
  // fix the lateral offset and heading and leave the along-axis position where it was.
  PointCloud2 target, source;
  Sample(target, {-15, -1}, {15, -1}, 0.1, 0.0);
  Sample(target, {-15, 1}, {15, 1}, 0.1, 0.0);
  const Pose2 truth(0.3, 0.02, 0.01);
  for (const auto& p : target) source.push_back(truth.inverse() * (p + Eigen::Vector2d(0.05, 0)));
  const KdTree2 tree(target);
  const Pose2 start = truth * Pose2(0.02, 0.03, 0.004);
  IcpOptions o;
  const Pose2 r = RefinePointToLine(source, tree, start, 0.2, 20, o);
  const Pose2 shifted_truth = Pose2(-0.05, 0.0, 0.0) * truth;  // the samples' shift
  EXPECT_LT(std::abs(r.y() - shifted_truth.y()), 2e-3) << r;
  EXPECT_LT(std::abs(NormalizeAngle(r.theta() - truth.theta())), 1e-4) << r;
  EXPECT_LT(std::abs(r.x() - start.x()), 0.06) << r;  // no slide along the walls
}

TEST(TargetNormals, SharedNormalsChangeNothing) {
  const InterleavedRoom room;
  const KdTree2 tree(room.target);
  IcpOptions o;
  o.point_to_line_iterations = 10;
  TargetNormals normals(tree, o.normal_neighbors, o.normal_radius);
  for (const Pose2& d : {Pose2(), Pose2(0.1, 0.05, 0.02), Pose2(-0.08, 0.1, -0.03)}) {
    const IcpResult fresh = Align(room.source, tree, room.truth * d, o);
    const IcpResult shared = Align(room.source, tree, room.truth * d, o, &normals);
    EXPECT_EQ(fresh.T_target_source.vector(), shared.T_target_source.vector());
    EXPECT_EQ(fresh.information, shared.information);
    EXPECT_EQ(fresh.inliers, shared.inliers);
  }
  for (std::size_t i = 0; i < tree.size(); ++i) {
    EXPECT_EQ(normals[i], EstimateNormal(tree, i, o.normal_neighbors, o.normal_radius)) << i;
  }
  // Normals of another tree, or of another neighbourhood, are not used.
  const KdTree2 other(room.source);
  EXPECT_TRUE(normals.Serves(tree, o));
  EXPECT_FALSE(normals.Serves(other, o));
  IcpOptions wider = o;
  wider.normal_radius = 0.5;
  EXPECT_FALSE(normals.Serves(tree, wider));
  EXPECT_EQ(Align(room.source, tree, room.truth, wider, &normals).information,
            Align(room.source, tree, room.truth, wider).information);
}

TEST(CorrespondenceSearch, SharedAcrossMatchesOfOneScanChangesNothing) {
  // Tracking shares one search between a scan's match, its re-search and its second polish.
  const InterleavedRoom room;
  const KdTree2 tree(room.target);
  IcpOptions o;
  o.point_to_line_iterations = 10;
  CorrespondenceSearch search(room.source, tree);
  for (const Pose2& d : {Pose2(), Pose2(0.1, 0.05, 0.02), Pose2(-0.08, 0.1, -0.03)}) {
    const IcpResult fresh = Align(room.source, tree, room.truth * d, o);
    const IcpResult shared = Align(room.source, tree, room.truth * d, o, nullptr, &search);
    EXPECT_EQ(fresh.T_target_source.vector(), shared.T_target_source.vector());
    EXPECT_EQ(fresh.information, shared.information);
    EXPECT_EQ(fresh.inliers, shared.inliers);
    const IcpResult again = PolishAgain(room.source, tree, fresh, 0.1, o);
    const IcpResult again_shared = PolishAgain(room.source, tree, shared, 0.1, o, nullptr, &search);
    EXPECT_EQ(again.T_target_source.vector(), again_shared.T_target_source.vector());
    EXPECT_EQ(again.information, again_shared.information);
  }
}

TEST(CorrespondenceSearch, ASearchOverAnotherScanIsNotUsed) {
  // A search serves only the source and target it was made for; given for another scan it is
  // left alone (as TargetNormals over another target), and the match is as without it.
  const InterleavedRoom room;
  const KdTree2 tree(room.target);
  PointCloud2 other = room.source;
  other.resize(other.size() / 2);
  CorrespondenceSearch wrong(other, tree);
  EXPECT_TRUE(wrong.Serves(other, tree));
  EXPECT_FALSE(wrong.Serves(room.source, tree));
  IcpOptions o;
  o.point_to_line_iterations = 10;
  const Pose2 guess = room.truth * Pose2(0.1, 0.05, 0.02);
  const IcpResult fresh = Align(room.source, tree, guess, o);
  const IcpResult given = Align(room.source, tree, guess, o, nullptr, &wrong);
  EXPECT_EQ(fresh.T_target_source.vector(), given.T_target_source.vector());
  EXPECT_EQ(fresh.information, given.information);
  EXPECT_EQ(wrong.searches(), 0u);
}

TEST(PointToLine, TooFewNormalsLeavesThePose) {
  PointCloud2 blob;
  for (int i = 0; i < 4; ++i) blob.emplace_back(0.01 * (i % 2), 0.01 * (i / 2));
  const KdTree2 tree(blob);
  const Pose2 start(0.001, 0.0, 0.0);
  const Pose2 r = RefinePointToLine(blob, tree, start, 0.5, 10, IcpOptions{});
  EXPECT_EQ(r.x(), start.x());
  EXPECT_EQ(r.y(), start.y());
  EXPECT_EQ(r.theta(), start.theta());
}

}  // namespace
}  // namespace slam2d
