// SPDX-License-Identifier: MIT
// The pipeline's covariance bookkeeping against independent answers.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>
#include <random>

#include "motion_model.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/sim/odometry_model.h"
#include "slam2d/sim/random.h"

namespace slam2d::pipeline {
namespace {

TEST(MotionModel, FusionTakesOdometryAlongTheDegenerateAxis) {
  // ICP knows y and theta well, nothing about x (a corridor along x).
  const Pose2 guess(1.0, 2.0, 0.0);
  const Pose2 icp(1.3, 2.05, 0.01);
  Eigen::Matrix3d icp_info = Eigen::Vector3d(0.0, 1e6, 1e6).asDiagonal();
  const Eigen::Matrix3d odo_info = Eigen::Vector3d(100.0, 100.0, 100.0).asDiagonal();
  const Pose2 fused = FuseWithOdometry(icp, icp_info, guess, odo_info);
  EXPECT_NEAR(fused.x(), guess.x(), 1e-3);  // x from odometry
  EXPECT_NEAR(fused.y(), icp.y(), 1e-3);    // y and theta from ICP
  EXPECT_NEAR(fused.theta(), icp.theta(), 1e-4);
}

TEST(MotionModel, FusionWithEqualInformationIsTheMidpoint) {
  const Pose2 guess(0.0, 0.0, 0.0), icp(0.2, -0.1, 0.02);
  const Eigen::Matrix3d info = Eigen::Matrix3d::Identity() * 50.0;
  const Pose2 fused = FuseWithOdometry(icp, info, guess, info);
  EXPECT_NEAR(fused.x(), 0.1, 1e-3);
  EXPECT_NEAR(fused.y(), -0.05, 1e-3);
  EXPECT_NEAR(fused.theta(), 0.01, 1e-9);
}

TEST(MotionModel, DegenerateAxisMotionIsRemoved) {
  const Pose2 guess(1.0, 2.0, 0.5);
  const Pose2 icp = guess * Pose2(0.4, 0.03, 0.01);  // slid 0.4 m along the robot's x
  const Pose2 kept = RemoveDegenerateMotion(guess, icp, Eigen::Vector2d(1.0, 0.0));
  const Pose2 d = guess.between(kept);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.y(), 0.03, 1e-12);
  EXPECT_NEAR(d.theta(), 0.01, 1e-12);
}

TEST(MotionModel, PropagatedCovarianceMatchesMonteCarlo) {
  const Pose2 T_world_a(1.0, -2.0, 0.7), T_a_b(2.0, 0.5, 0.3);
  Eigen::Matrix3d cov_a = Eigen::Vector3d(0.01, 0.02, 0.001).asDiagonal();
  cov_a(0, 1) = cov_a(1, 0) = 0.005;
  const Eigen::Matrix3d cov_inc = Eigen::Vector3d(0.004, 0.001, 0.0005).asDiagonal();
  const Eigen::Matrix3d predicted = PropagateCovariance(cov_a, T_world_a, T_a_b, cov_inc);

  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Matrix3d La = cov_a.llt().matrixL(), Li = cov_inc.llt().matrixL();
  const Pose2 mean_b = T_world_a * T_a_b;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d za(n01(rng), n01(rng), n01(rng)), zi(n01(rng), n01(rng), n01(rng));
    // World-frame additive perturbation of a; the increment's noise in frame b.
    const Eigen::Vector3d da = La * za;
    const Pose2 a(T_world_a.x() + da.x(), T_world_a.y() + da.y(), T_world_a.theta() + da.z());
    const Pose2 b = a * T_a_b * Pose2::FromVector(Li * zi);
    Eigen::Vector3d d(b.x() - mean_b.x(), b.y() - mean_b.y(), NormalizeAngle(b.theta() - mean_b.theta()));
    sample += d * d.transpose();
  }
  sample /= n;
  // First-order propagation: agreement within a few percent of the largest variance.
  EXPECT_LT((sample - predicted).cwiseAbs().maxCoeff(), 0.05 * predicted.diagonal().maxCoeff())
      << "sample\n" << sample << "\npredicted\n" << predicted;
}

TEST(MotionModel, ChainStepsSumToTheCovariancePropagatedAlongTheChain) {
  // A chain of keyframes with random edges: the last pose's covariance with keyframe k held
  // fixed, propagated edge by edge from k (PropagateCovariance, checked by Monte Carlo above),
  // equals the sum of what each edge after k adds (ChainStepCovariance), for every k.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose2> poses{Pose2(0.5, -1.0, 0.3)};
  std::vector<Pose2> edges{Pose2()};
  std::vector<Eigen::Matrix3d> covs{Eigen::Matrix3d::Zero()};
  for (int i = 1; i < 12; ++i) {
    edges.emplace_back(0.3 + 0.2 * u(rng), 0.1 * u(rng), 0.4 * u(rng));
    poses.push_back(poses.back() * edges.back());
    Eigen::Matrix3d a = Eigen::Matrix3d::NullaryExpr([&] { return u(rng); });
    covs.push_back(1e-3 * (a * a.transpose() + Eigen::Matrix3d::Identity()));
  }
  const std::size_t last = poses.size() - 1;
  for (std::size_t k = 0; k < last; ++k) {
    Eigen::Matrix3d propagated = Eigen::Matrix3d::Zero();
    for (std::size_t i = k + 1; i <= last; ++i) {
      propagated = PropagateCovariance(propagated, poses[i - 1], edges[i], covs[i]);
    }
    Eigen::Matrix3d summed = Eigen::Matrix3d::Zero();
    for (std::size_t i = k + 1; i <= last; ++i) {
      summed += ChainStepCovariance(poses[i], poses[last], covs[i]);
    }
    EXPECT_LT((summed - propagated).cwiseAbs().maxCoeff(), 1e-12 + 1e-9 * propagated.norm())
        << "k=" << k << "\nsummed\n"
        << summed << "\npropagated\n"
        << propagated;
  }
  EXPECT_NEAR(ScaledPositionSigma(Eigen::Vector3d(4.0, 9.0, 1.0).asDiagonal(), 4.0), 6.0, 1e-12);
}

TEST(LoopClosureGate, ACandidateAFewKeyframesBackIsGatedWithTheChainNotTheMarginal) {
  // A long straight pass along x, keyframes 0.25 m apart: its first ten edges rest on odometry
  // alone (1 m sigma), the rest are scan matches (1 cm, 0.001 rad). After the pass the
  // marginal is 2 m: as found in the campus world (bench/pipeline/campus.sh) at t = 2470 s.
  const std::size_t n = 60, last = n - 1;
  std::vector<Pose2> poses;
  std::vector<Eigen::Matrix3d> edge_covs;
  for (std::size_t k = 0; k < n; ++k) {
    poses.emplace_back(0.25 * static_cast<double>(k), 0.0, 0.0);
    const double s = k == 0 ? 0.0 : k <= 10 ? 1.0 : 0.01, st = k <= 10 ? 0.05 : 0.001;
    edge_covs.push_back(Eigen::Vector3d(s * s, s * s, k == 0 ? 0.0 : st * st).asDiagonal());
  }
  const Eigen::Matrix3d marginal = Eigen::Vector3d(4.0, 0.25, 1e-3).asDiagonal();
  const std::vector<std::size_t> candidates{3, last - 16, 30};  // any order
  const auto covs = ChainGateCovariances(
      last, [&](std::size_t k) { return poses[k]; }, [&](std::size_t k) { return edge_covs[k]; },
      marginal, candidates);
  ASSERT_EQ(covs.size(), candidates.size());
  // Before the odometry-only stretch the chain is looser than the marginal: the marginal.
  EXPECT_EQ(covs[0], marginal);
  // After it, the chain from the candidate, as PropagateCovariance gives it edge by edge.
  for (std::size_t i : {std::size_t{1}, std::size_t{2}}) {
    Eigen::Matrix3d propagated = Eigen::Matrix3d::Zero();
    for (std::size_t k = candidates[i] + 1; k <= last; ++k) {
      propagated = PropagateCovariance(propagated, poses[k - 1], poses[k - 1].between(poses[k]),
                                       edge_covs[k]);
    }
    EXPECT_LT((covs[i] - propagated).cwiseAbs().maxCoeff(), 1e-12) << "candidate " << candidates[i];
  }
  // A match 16 keyframes back that slides 2.7 m along the pass (one of a corridor's repeats):
  // the marginal lets it through the 99.9 % gate, the chain does not.
  const Pose2 guess = poses[last - 16].between(poses[last]);
  const Pose2 measured = guess * Pose2(-2.7, 0.0, 0.0);
  const Eigen::Matrix3d match_cov = Eigen::Vector3d(1e-4, 1e-4, 1e-6).asDiagonal();
  EXPECT_LT(LoopClosureChi2(guess, measured, poses[last], marginal, 4.0, match_cov), 16.27);
  EXPECT_GT(LoopClosureChi2(guess, measured, poses[last], covs[1], 4.0, match_cov), 1000.0);
}

TEST(MotionModel, MatchCovarianceOfSingularInformationIsLargeInTheNullDirection) {
  const Eigen::Matrix3d info = Eigen::Vector3d(0.0, 1e4, 1e4).asDiagonal();
  const Eigen::Matrix3d cov = MatchCovariance(info, MatchNoiseFloor{});
  EXPECT_GT(cov(0, 0), 100.0);
  EXPECT_NEAR(cov(1, 1), 1e-4 + 0.01 * 0.01, 1e-6);
}

TEST(MotionModel, OdometryCovarianceCoversTheSimulatedOdometry) {
  // The odometry the simulator makes (sim::SampleOdometryMotion, Thrun et al. 2005, Table 5.6,
  // with its scale errors) sampled through the composition: for each true increment
  // T_prev_curr, the error in the frame of curr, delta^-1 * measured, has a mean square (bias
  // included) per axis that OdometryCovariance covers. Each of its terms matters: without the
  // per-metre terms the 1 m step, without the per-radian one the turn on the spot, falls
  // outside. The model has no translation noise from rotation (Table 5.6's alpha4): on the
  // spot only its 1 cm floor stands against the simulator's 1.24 cm rms per axis, so there
  // the heading alone is checked.
  const OdometryNoise noise;
  const sim::OdometryNoise simulated;
  sim::Rng rng(17);
  struct Motion {
    Pose2 delta;
    bool check_translation;
  };
  for (const Motion& m :
       {Motion{Pose2(1.0, 0.0, 0.0), true}, Motion{Pose2(0.05, 0.0, 0.01), true},
        Motion{Pose2(0.3, 0.05, 0.4), true}, Motion{Pose2(0.0, 0.0, 0.8), false},
        Motion{Pose2(0.5, -0.2, -0.3), true}, Motion{Pose2(2.0, 0.3, 1.2), true}}) {
    const Eigen::Vector3d u = sim::OdometryDecompose(Pose2(), m.delta);
    Eigen::Vector3d mean_square = Eigen::Vector3d::Zero();
    const int draws = 20000;
    for (int k = 0; k < draws; ++k) {
      const Pose2 measured = sim::OdometryCompose(sim::SampleOdometryMotion(u, simulated, rng));
      mean_square += m.delta.between(measured).vector().cwiseAbs2();
    }
    mean_square /= draws;
    const Eigen::Vector3d variance = OdometryCovariance(m.delta, noise).diagonal();
    for (int i = m.check_translation ? 0 : 2; i < 3; ++i) {
      EXPECT_LT(mean_square(i), variance(i))
          << "axis " << i << " of " << m.delta << ": simulated rms " << std::sqrt(mean_square(i))
          << ", modelled sigma " << std::sqrt(variance(i));
    }
  }
}

TEST(MotionModel, OdometryCovarianceGrowsFromTheFloorsWithMotion) {
  const OdometryNoise noise;
  // At rest the simulated odometry does not move at all; the model keeps its floors, so the
  // information stays finite.
  const Eigen::Matrix3d still = OdometryCovariance(Pose2(), noise);
  EXPECT_EQ(still, Eigen::Vector3d(noise.translation_floor * noise.translation_floor,
                                   noise.translation_floor * noise.translation_floor,
                                   noise.rotation_floor * noise.rotation_floor)
                       .asDiagonal()
                       .toDenseMatrix());
  // Longer and sharper motions are less certain on every axis, whatever their direction.
  const Eigen::Vector3d one = OdometryCovariance(Pose2(1.0, 0.0, 0.5), noise).diagonal();
  for (const Pose2& more : {Pose2(2.0, 0.0, 0.5), Pose2(0.0, -1.5, -0.5), Pose2(1.0, 0.0, -0.9)}) {
    const Eigen::Vector3d d = OdometryCovariance(more, noise).diagonal();
    EXPECT_TRUE((d.array() >= one.array()).all() && (d.array() > one.array()).any())
        << more << ": " << d.transpose() << " vs " << one.transpose();
  }
}

}  // namespace
}  // namespace slam2d::pipeline

namespace slam2d::pipeline {
namespace {

TEST(LoopClosureGate, ResidualAndCovariancesAreInTheCurrentKeyframesFrame) {
  // The candidate faces +x, the current keyframe +y (90 degrees apart). A partial corridor
  // closure carries no information along the current keyframe's own x axis (world y).
  const Pose2 T_world_candidate(0.0, 0.0, 0.0), T_world_current(3.0, 1.0, 1.5707963267948966);
  const Pose2 guess = T_world_candidate.between(T_world_current);
  Eigen::Matrix3d match_cov = Eigen::Vector3d(0.01 * 0.01, 0.01 * 0.01, 1e-4).asDiagonal();
  match_cov(0, 0) += 1e4;  // unconstrained along the current frame's x
  const Eigen::Matrix3d no_state = Eigen::Matrix3d::Zero();
  // 2 m along the unconstrained axis: consistent.
  EXPECT_LT(LoopClosureChi2(guess, guess * Pose2(2.0, 0.0, 0.0), T_world_current, no_state, 4.0,
                            match_cov),
            0.01);
  // 5 cm sideways: 25 sigma, inconsistent.
  const double sideways = LoopClosureChi2(guess, guess * Pose2(0.0, 0.05, 0.0), T_world_current,
                                          no_state, 4.0, match_cov);
  EXPECT_NEAR(sideways, (0.05 / 0.01) * (0.05 / 0.01), 1e-6);

  // The state's world covariance is rotated into the current frame: 1 m std along world y
  // is the current frame's x, which then absorbs an x error but not a y error.
  Eigen::Matrix3d state_world = Eigen::Vector3d(1e-8, 1.0, 1e-8).asDiagonal();
  const Eigen::Matrix3d tight = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  EXPECT_NEAR(LoopClosureChi2(guess, guess * Pose2(0.5, 0.0, 0.0), T_world_current, state_world,
                              1.0, tight),
              0.25 / (1.0 + 1e-4), 1e-6);
  EXPECT_GT(LoopClosureChi2(guess, guess * Pose2(0.0, 0.5, 0.0), T_world_current, state_world,
                            1.0, tight),
            1000.0);
}

/// A correction of k sigmas along one axis of the guess's frame has chi2 k^2, whatever the
/// guess's heading; the heading wraps, so a correction of 2 pi - a is one of -a.
TEST(OdometryGate, ChiSquareIsTheCorrectionInSigmasInTheGuessFrame) {
  const Pose2 delta(0.3, 0.0, 0.2);
  const Eigen::Matrix3d cov = pipeline::OdometryCovariance(delta, OdometryNoise{});
  const Eigen::Matrix3d info = pipeline::SafeInverse(cov);
  const double sx = std::sqrt(cov(0, 0)), sth = std::sqrt(cov(2, 2));
  for (double heading : {2.5, 0.0, -3.0}) {
    const Pose2 guess(2.0, -1.0, heading);
    EXPECT_NEAR(pipeline::OdometryChi2(guess, guess * Pose2(3.0 * sx, 0.0, 0.0), info), 9.0, 1e-9);
    EXPECT_NEAR(pipeline::OdometryChi2(guess, guess * Pose2(0.0, -2.0 * sx, 0.0), info), 4.0, 1e-9);
    EXPECT_NEAR(pipeline::OdometryChi2(guess, guess * Pose2(0.0, 0.0, 5.0 * sth), info), 25.0, 1e-9);
    EXPECT_NEAR(pipeline::OdometryChi2(guess, guess * Pose2(0.0, 0.0, 2.0 * std::numbers::pi - 5.0 * sth), info),
                25.0, 1e-6);
    EXPECT_NEAR(pipeline::OdometryChi2(guess, guess, info), 0.0, 1e-12);
  }
}

TEST(SearchWindow, PerAxisInTheCandidatesFrameAndHeadingWrapped) {
  // The guess is turned by 90 degrees: the window's axes stay the candidate frame's x and y
  // (the correlative search shifts the translation on the candidate's grid).
  const Pose2 guess(2.0, 1.0, 1.5707963267948966);
  EXPECT_TRUE(InsideSearchWindow(guess, Pose2(2.9, 1.9, 1.6), 1.0, 0.1));
  EXPECT_FALSE(InsideSearchWindow(guess, Pose2(3.1, 1.0, 1.57), 1.0, 0.1));   // x out
  EXPECT_FALSE(InsideSearchWindow(guess, Pose2(2.0, -0.1, 1.57), 1.0, 0.1));  // y out
  EXPECT_FALSE(InsideSearchWindow(guess, Pose2(2.0, 1.0, 1.8), 1.0, 0.1));    // heading out
  // Headings near +-pi: 3.1 and -3.1 are 0.083 rad apart, not 6.2.
  EXPECT_TRUE(InsideSearchWindow(Pose2(0.0, 0.0, 3.1), Pose2(0.0, 0.0, -3.1), 0.5, 0.1));
  EXPECT_FALSE(InsideSearchWindow(Pose2(0.0, 0.0, 3.1), Pose2(0.0, 0.0, -3.1), 0.5, 0.05));
}

TEST(AliasPeriod, CorrectionsFromHalfThePeriodOnAreRejectedInAnyDirection) {
  const Pose2 guess(2.0, 1.0, 0.3);
  const Eigen::Vector2d alias(2.5, 0.0);  // second peak 2.5 m from the best, along x
  EXPECT_FALSE(BeyondHalfAliasPeriod(guess, guess, alias));
  EXPECT_FALSE(BeyondHalfAliasPeriod(guess, Pose2(3.0, 1.5, 0.3), alias));  // 1.118 m < 1.25
  EXPECT_TRUE(BeyondHalfAliasPeriod(guess, Pose2(3.25, 1.0, 0.3), alias));  // 1.25 m, along it
  EXPECT_TRUE(BeyondHalfAliasPeriod(guess, Pose2(2.0, 2.3, 0.3), alias));   // 1.3 m, across it
  EXPECT_FALSE(BeyondHalfAliasPeriod(guess, Pose2(2.0, 1.0, 0.3 + 3.0), alias));  // heading only
  EXPECT_FALSE(BeyondHalfAliasPeriod(guess, Pose2(9.0, 9.0, 0.3), Eigen::Vector2d::Zero()));
}

TEST(SearchWindow, HoldsEveryPlacementTheCorrelativeSearchReports) {
  // A room (walls every 1 cm) matched from guesses offset by up to twice the window: every
  // placement the search reports lies inside the window grown by its own discretisation (one
  // cell, one heading step), and a truth inside the window is found there.
  PointCloud2 room;
  for (int i = 0; i <= 400; ++i) {
    const double s = 0.01 * i;
    room.emplace_back(s, 0.0);
    room.emplace_back(s, 3.0);
    if (i <= 300) {
      room.emplace_back(0.0, s);
      room.emplace_back(4.0, s);
    }
  }
  for (int i = 0; i <= 50; ++i) room.emplace_back(1.5 + 0.01 * i, 1.2);  // breaks the symmetry
  const LikelihoodGrid grid = BuildLikelihoodGrid(room, {});
  const Pose2 truth(0.3, -0.2, 0.05);
  PointCloud2 source;
  for (const auto& p : room) source.push_back(truth.inverse() * p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CorrelativeOptions o;
  o.linear_window = 0.4;
  o.angular_window = 0.1;
  o.min_score = 0.0;
  int found_inside = 0, inside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose2 guess = truth * Pose2(0.8 * u(rng), 0.8 * u(rng), 0.2 * u(rng));
    const CorrelativeResult r = MatchCorrelative(source, grid, guess, o);
    ASSERT_TRUE(r.found);
    const double step = 0.02;  // > the search's heading step for a 5 m scan at 5 cm cells
    EXPECT_TRUE(InsideSearchWindow(guess, r.T_target_source, o.linear_window + grid.resolution,
                                   o.angular_window + step));
    if (InsideSearchWindow(guess, truth, o.linear_window - grid.resolution,
                           o.angular_window - step)) {
      ++inside;
      const Pose2 d = truth.between(r.T_target_source);
      found_inside += d.translation().norm() < 0.1 && std::abs(d.theta()) < 0.03;
    }
  }
  EXPECT_GT(inside, 3);
  EXPECT_EQ(found_inside, inside);
}

}  // namespace
}  // namespace slam2d::pipeline
