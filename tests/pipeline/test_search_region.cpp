// SPDX-License-Identifier: MIT
// The loop search's per-candidate regions (PathRegions) against a Monte Carlo of the paths
// they sum along, and against the regions' own bound.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "motion_model.h"
#include "search_region.h"

namespace slam2d::pipeline {
namespace {

/// A keyframe chain round a 12 m x 8 m block (0.5 m edges, turns at the corners), closed by a
/// link from keyframe `link_from` to the last-but-few keyframe `link_to` near it.
struct LoopChain {
  std::vector<Pose2> poses, edges;  ///< edges[n]: T_{n-1,n} (edges[0] unused)
  std::vector<Eigen::Matrix3d> covs;
  GraphLink link;

  LoopChain() {
    poses.emplace_back(0.0, 0.0, 0.0);
    edges.emplace_back();
    covs.push_back(Eigen::Matrix3d::Identity() * 1e12);  // no chain edge into the first
    const int sides[4] = {24, 16, 24, 16};
    for (int s = 0; s < 4; ++s) {
      for (int i = 0; i < sides[s]; ++i) {
        const bool corner = i + 1 == sides[s];
        edges.emplace_back(0.5, 0.0, corner ? std::numbers::pi / 2 : 0.0);
        poses.push_back(poses.back() * edges.back());
        covs.push_back(Eigen::Vector3d(1e-4, 4e-5, 3e-6).asDiagonal());
      }
    }
    for (int i = 0; i < 6; ++i) {  // on past the start
      edges.emplace_back(0.5, 0.0, 0.0);
      poses.push_back(poses.back() * edges.back());
      covs.push_back(Eigen::Vector3d(1e-4, 4e-5, 3e-6).asDiagonal());
    }
    link.from = 3;
    link.to = poses.size() - 3;  // 80 + 3, the same place as keyframe 3
    link.cov = Eigen::Vector3d(4e-4, 4e-4, 1e-5).asDiagonal();
  }
  std::size_t last() const { return poses.size() - 1; }
  ChainView view() const {
    return {[this](std::size_t k) { return poses[k]; },
            [this](std::size_t k) { return covs[k]; }};
  }
};

/// The last keyframe's pose with keyframe k held at its own, composed along the path k -> the
/// link's `from` (the chain, either way) -> the link -> the chain on to the last, every edge
/// perturbed by its covariance in its own frame; `via_link` false: the chain from k alone.
Pose2 Compose(const LoopChain& c, std::size_t k, bool via_link, std::mt19937& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto noisy = [&](const Pose2& edge, const Eigen::Matrix3d& cov) {
    const Eigen::Matrix3d L = cov.llt().matrixL();
    return edge * Pose2::FromVector(L * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
  };
  const auto forward = [&](Pose2 T, std::size_t from, std::size_t to) {  // from < to
    for (std::size_t n = from + 1; n <= to; ++n) T = T * noisy(c.edges[n], c.covs[n]);
    return T;
  };
  Pose2 T = c.poses[k];
  if (!via_link) return forward(T, k, c.last());
  const std::size_t f = c.link.from;
  if (k <= f) {
    T = forward(T, k, f);
  } else {
    for (std::size_t n = k; n > f; --n) T = T * noisy(c.edges[n], c.covs[n]).inverse();
  }
  T = T * noisy(c.poses[f].between(c.poses[c.link.to]), c.link.cov);
  return forward(T, c.link.to, c.last());
}

Eigen::Matrix3d MonteCarlo(const LoopChain& c, std::size_t k, bool via_link) {
  std::mt19937 rng(11 + static_cast<unsigned>(k));
  const Pose2 mean = c.poses[c.last()];
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const Pose2 T = Compose(c, k, via_link, rng);
    const Eigen::Vector3d d(T.x() - mean.x(), T.y() - mean.y(), NormalizeAngle(T.theta() - mean.theta()));
    cov += d * d.transpose();
  }
  return cov / n;
}

void ExpectClose(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, const char* what) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 0.05 * b.diagonal().maxCoeff())
      << what << "\nregion\n" << a << "\nMonte Carlo\n" << b;
}

TEST(PathRegions, EachKeyframesRegionIsItsSmallestPathsCovarianceByMonteCarlo) {
  const LoopChain c;
  PathRegions regions;
  const Eigen::Matrix3d bound = Eigen::Matrix3d::Identity() * 25.0;  // 5 m: every path is smaller
  regions.Compute(c.last(), c.view(), {c.link}, bound);
  // Near the link's `from` (either side of it) the path through the link is the smaller; a few
  // keyframes back along the chain, the chain.
  for (const std::size_t k : {std::size_t{0}, std::size_t{3}, std::size_t{9}}) {
    ExpectClose(regions.Of(k), MonteCarlo(c, k, true), "through the link");
    EXPECT_LT(regions.SigmaOf(k), ScaledPositionSigma(MonteCarlo(c, k, false), 1.0));
  }
  ExpectClose(regions.Of(c.last() - 5), MonteCarlo(c, c.last() - 5, false), "along the chain");
  EXPECT_NEAR(regions.SigmaOf(9), ScaledPositionSigma(regions.Of(9), 1.0), 1e-12);
}

TEST(PathRegions, NoRegionExceedsTheBoundAndWithoutLinksTheChainIsTheRegion) {
  const LoopChain c;
  PathRegions regions;
  const Eigen::Matrix3d bound = Eigen::Matrix3d::Identity() * 0.01;  // 0.1 m
  regions.Compute(c.last(), c.view(), {}, bound);
  int bounded = 0, chained = 0;
  for (std::size_t k = 0; k < c.last(); ++k) {
    Eigen::Matrix3d chain = Eigen::Matrix3d::Zero();
    for (std::size_t n = k + 1; n <= c.last(); ++n) {
      chain += ChainStepCovariance(c.poses[n], c.poses[c.last()], c.covs[n]);
    }
    if (ScaledPositionSigma(chain, 1.0) < 0.1) {
      EXPECT_LT((regions.Of(k) - chain).cwiseAbs().maxCoeff(), 1e-15) << "k=" << k;
      ++chained;
    } else {
      EXPECT_EQ(regions.Of(k), bound) << "k=" << k;
      EXPECT_EQ(regions.SigmaOf(k), 0.1);
      ++bounded;
    }
  }
  EXPECT_GT(chained, 0);
  EXPECT_GT(bounded, 0);
  // A link to a keyframe out of the chain's reach brings it in, at what the link adds to its
  // other end's region; a second link on from it, the keyframe at its other end.
  std::size_t unreached = c.last() - 1;
  while (regions.Of(unreached) != bound) --unreached;
  const std::size_t near = c.last() - 1, far = unreached / 2;
  const Eigen::Matrix3d link_cov = Eigen::Vector3d(1e-6, 2e-6, 1e-8).asDiagonal();
  regions.Compute(c.last(), c.view(), {{near, unreached, link_cov}, {unreached, far, link_cov}},
                  bound);
  const Pose2& T_last = c.poses[c.last()];
  const Eigen::Matrix3d one =
      regions.Of(near) + ChainStepCovariance(c.poses[unreached], T_last, link_cov);
  EXPECT_LT((regions.Of(unreached) - one).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Matrix3d two = one + ChainStepCovariance(c.poses[far], T_last, link_cov);
  EXPECT_LT((regions.Of(far) - two).cwiseAbs().maxCoeff(), 1e-15);
  // And the chain on from there, a little larger at each step.
  EXPECT_GT(regions.SigmaOf(far - 1), regions.SigmaOf(far));
  EXPECT_LT(regions.SigmaOf(far - 1), 0.1);
}

TEST(PathRegions, TheChainIsNotCrossedWhereNoEdgeLeadsIn) {
  LoopChain c;
  c.covs[c.last() - 2] = Eigen::Matrix3d::Identity() * 1e12;  // a run starts there
  PathRegions regions;
  const Eigen::Matrix3d bound = Eigen::Matrix3d::Identity() * 25.0;
  regions.Compute(c.last(), c.view(), {}, bound);
  EXPECT_LT(regions.SigmaOf(c.last() - 2), 0.1);
  EXPECT_EQ(regions.Of(c.last() - 3), bound);
  EXPECT_EQ(regions.Of(0), bound);
}

}  // namespace
}  // namespace slam2d::pipeline
