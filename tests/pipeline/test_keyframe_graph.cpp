// SPDX-License-Identifier: MIT
// The keyframe graph: chain edges weighted as documented, the newest keyframe's propagated
// covariance against the back end's marginal, and merged points against brute force.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "keyframe_graph.h"
#include "motion_model.h"

namespace slam2d::pipeline {
namespace {

KeyframeInput Input(std::size_t index, const Pose2& T_world,
                    std::optional<Eigen::Matrix3d> information, PointCloud2 points = {}) {
  KeyframeInput in;
  in.scan_index = index;
  in.timestamp = static_cast<double>(index);
  in.T_world = T_world;
  in.points = std::move(points);
  in.match_information = information;
  return in;
}

Eigen::Matrix3d SomeInformation(double scale) {
  Eigen::Matrix3d a;
  a << 3.0, 0.4, 0.1, 0.4, 2.0, -0.2, 0.1, -0.2, 5.0;
  return scale * a * a.transpose();
}

/// Keyframes at p0, p1, p2: the second placed by a match, the third by a match of `third`'s
/// information or, without, by odometry alone.
void AddThree(KeyframeGraph& g, const Pose2& p0, const Pose2& p1, const Pose2& p2,
              std::optional<Eigen::Matrix3d> third) {
  g.Add(Input(0, p0, std::nullopt));
  g.Add(Input(3, p1, SomeInformation(1e4)));
  g.Add(Input(7, p2, third));
}

TEST(KeyframeGraph, ChainEdgesAddMatchAndOdometryInformation) {
  const PipelineConfig config;
  KeyframeGraph g(config);
  const Pose2 p0(1.0, 2.0, 0.3), p1(1.5, 2.2, 0.4), p2(1.9, 2.9, 0.1);
  AddThree(g, p0, p1, p2, std::nullopt);
  ASSERT_EQ(g.size(), 3u);
  ASSERT_EQ(g.graph().edges().size(), 2u);
  const Edge& matched = g.graph().edges()[0];
  const Edge& odometry = g.graph().edges()[1];
  EXPECT_EQ(matched.kind, EdgeKind::kScanMatch);
  EXPECT_EQ(odometry.kind, EdgeKind::kOdometry);
  EXPECT_TRUE(matched.measurement.isApprox(p0.between(p1), 1e-12));
  const Eigen::Matrix3d want = MatchCovariance(SomeInformation(1e4), config.match_noise).inverse() +
                               OdometryCovariance(p0.between(p1), config.odometry_noise).inverse();
  EXPECT_TRUE(matched.information.isApprox(want, 1e-9)) << matched.information << "\n" << want;
  // Without a match: odometry's information and a 100 m sigma's worth of the match's.
  const Eigen::Matrix3d want_odo =
      OdometryCovariance(p1.between(p2), config.odometry_noise).inverse() +
      Eigen::Matrix3d::Identity() * 1e-4;
  EXPECT_TRUE(odometry.information.isApprox(want_odo, 1e-9));
  EXPECT_EQ(g[2].scan_index, 7u);
  EXPECT_TRUE(g.pose(1).isApprox(p1, 1e-12));
}

TEST(KeyframeGraph, ChainEdgesAndLoopClosuresAreWhatTheSearchRegionsSumAlong) {
  const PipelineConfig config;
  KeyframeGraph g(config);
  const Pose2 p0(1.0, 2.0, 0.3), p1(1.5, 2.2, 0.4), p2(1.9, 2.9, 0.1);
  AddThree(g, p0, p1, p2, SomeInformation(1e3));
  // The first keyframe has no chain edge into it; the others add their edge's covariance and
  // the drift model's, from the edge's measurement.
  EXPECT_EQ(g[0].search_edge_cov, Keyframe::kNoChainEdge);
  for (std::size_t k = 1; k < 3; ++k) {
    const Eigen::Matrix3d want =
        g[k].edge_cov + DriftCovariance(g.pose(k - 1).between(g.pose(k)), config.loop_closure);
    EXPECT_TRUE(g[k].search_edge_cov.isApprox(want, 1e-12)) << k;
    EXPECT_TRUE(g.chain_view().edge_cov(k).isApprox(want, 1e-12));
    EXPECT_TRUE(g.chain_view().pose(k).isApprox(g.pose(k), 1e-15));
  }
  EXPECT_TRUE(g.links().empty());
  ASSERT_EQ(g.positions().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(g.positions()[k], g.pose(k).translation());
  Edge closure;
  closure.from = g[0].id;
  closure.to = g[2].id;
  closure.measurement = p0.between(p2) * Pose2(0.3, 0.0, 0.0);  // pulls keyframe 2 on
  closure.information = SomeInformation(50.0);
  closure.kind = EdgeKind::kLoopClosure;
  g.AddLoopClosure(closure, {closure.from, closure.to, 1.0, 0.01, 0.0});
  ASSERT_EQ(g.links().size(), 1u);
  EXPECT_EQ(g.links()[0].from, 0u);
  EXPECT_EQ(g.links()[0].to, 2u);
  EXPECT_TRUE((g.links()[0].cov * closure.information).isIdentity(1e-9));
  // The positions follow the poses the optimisation moves.
  const Eigen::Vector2d before = g.positions()[2];
  g.Reoptimize();
  EXPECT_GT((g.pose(2).translation() - before).norm(), 0.01);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(g.positions()[k], g.pose(k).translation());
}

TEST(KeyframeGraph, PropagatedCovarianceIsTheBackEndsMarginalOnAChain) {
  // On a chain whose measurements agree with the poses, the back end's marginal of the newest
  // keyframe (a sparse Cholesky inverse) and the covariance propagated edge by edge are the
  // same first-order quantity computed two ways.
  const PipelineConfig config;
  KeyframeGraph g(config);
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  Pose2 T;
  for (std::size_t k = 0; k < 30; ++k) {
    g.Add(Input(k, T, k % 3 == 2 ? std::nullopt : std::optional(SomeInformation(1e3))));
    T = T * Pose2(0.3 + 0.05 * n(rng), 0.05 * n(rng), 0.2 * n(rng));
  }
  const Eigen::Matrix3d propagated = g.newest_covariance();
  g.Reoptimize();
  const Eigen::Matrix3d marginal = g.newest_covariance();
  EXPECT_TRUE(propagated.isApprox(marginal, 1e-6)) << propagated << "\n\n" << marginal;
  EXPECT_GT(propagated(0, 0), 1e-4);  // not trivially zero
}

TEST(KeyframeGraph, SearchRegionHoldsMonteCarloChainsOfItsModel) {
  // Chains whose every edge errs by a sample of its covariance plus the drift model's: the
  // search region's 3-sigma radius (largest position sigma) and heading window hold the true
  // end pose as often as a Gaussian of that covariance does, and its Mahalanobis^2 averages 3.
  const PipelineConfig config;
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Pose2> steps;
  for (int k = 0; k < 60; ++k) steps.emplace_back(0.25, 0.02 * n(rng), 0.15 * n(rng));
  const Eigen::Matrix3d info = SomeInformation(2e3);
  KeyframeGraph g(config);
  Pose2 T;
  g.Add(Input(0, T, std::nullopt));
  for (std::size_t k = 0; k < steps.size(); ++k) {
    T = T * steps[k];
    g.Add(Input(k + 1, T, info));
  }
  const Eigen::Matrix3d region = g.search_covariance();
  const Eigen::Matrix3d region_inverse = region.inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(region.topLeftCorner<2, 2>());
  const double radius = 3.0 * std::sqrt(es.eigenvalues().maxCoeff());
  const double window = 3.0 * std::sqrt(region(2, 2));
  int inside = 0;
  double m2 = 0.0;
  const int samples = 4000;
  for (int s = 0; s < samples; ++s) {
    Pose2 sampled;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const Edge& e = g.graph().edges()[k];
      const Eigen::Matrix3d cov =
          e.information.inverse() + DriftCovariance(e.measurement, config.loop_closure);
      const Eigen::Matrix3d L = cov.llt().matrixL();
      const Eigen::Vector3d w = L * Eigen::Vector3d(n(rng), n(rng), n(rng));
      // The back end's edge error is a right perturbation of the measurement.
      sampled = sampled * (steps[k] * Pose2(w.x(), w.y(), w.z()));
    }
    // The region is world-frame, as the back end's additive update of T's [x, y, theta].
    Eigen::Vector3d d(sampled.x() - T.x(), sampled.y() - T.y(),
                      NormalizeAngle(sampled.theta() - T.theta()));
    inside += d.head<2>().norm() <= radius && std::abs(d.z()) <= window;
    m2 += d.dot(region_inverse * d) / samples;
  }
  const double coverage = static_cast<double>(inside) / samples;
  EXPECT_GT(coverage, 0.985);
  EXPECT_NEAR(m2, 3.0, 0.3);
  // The drift model widens the chain's own covariance (what the back end's marginal says).
  EXPECT_GT(region(2, 2), 1.2 * g.newest_covariance()(2, 2));
}

TEST(KeyframeGraph, MergeMatchesBruteForce) {
  const PipelineConfig config;
  KeyframeGraph g(config);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::vector<Pose2> poses = {Pose2(0, 0, 0), Pose2(1, 0.5, 0.7), Pose2(2, -1, -2.0)};
  for (std::size_t k = 0; k < poses.size(); ++k) {
    PointCloud2 points;
    for (int i = 0; i < 200; ++i) points.emplace_back(u(rng), u(rng));
    g.Add(Input(k, poses[k], SomeInformation(1.0), points));
  }
  const Pose2 T_frame_world = Pose2(0.5, 0.2, 0.3).inverse();
  const double radius = 4.0;
  const PointCloud2 merged = g.Merge(1, 2, T_frame_world, radius, 0.0);
  PointCloud2 want;
  for (std::size_t k = 1; k <= 2; ++k) {
    for (const auto& p : g[k].points) {
      const Eigen::Vector2d q = T_frame_world * (poses[k] * p);
      if (q.norm() <= radius) want.push_back(q);
    }
  }
  ASSERT_EQ(merged.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_LT((merged[i] - want[i]).norm(), 1e-12);
  // With a voxel filter no two points share a voxel.
  const PointCloud2 voxel = g.Merge(0, 2, Pose2(), 100.0, 0.5);
  EXPECT_LT(voxel.size(), 600u);
  EXPECT_GT(voxel.size(), 100u);
}

}  // namespace
}  // namespace slam2d::pipeline
