// SPDX-License-Identifier: MIT
// Degenerate logs against exact ground truth: spinning on the spot, scans mostly at max range,
// jumps in time. No crash, every scan a finite pose, the condition reported where it is one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "pipeline_test_util.h"
#include "slam2d/core/laser_scan.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::OdometryOf;
using testing::RunPipeline;
using testing::RunResult;

bool Finite(const Pose2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.theta());
}

bool HasWarning(const PipelineStats& stats, const std::string& needle) {
  return std::any_of(stats.warnings.begin(), stats.warnings.end(),
                     [&](const std::string& w) { return w.find(needle) != std::string::npos; });
}

std::string Warnings(const PipelineStats& stats) {
  std::string all;
  for (const std::string& w : stats.warnings) all += "\n  " + w;
  return all.empty() ? " (none)" : all;
}

/// Every scan has a finite pose stamped with the scan's own timestamp.
void ExpectOneFinitePosePerScan(const RunResult& run, const std::vector<LaserScan>& scans) {
  ASSERT_EQ(run.trajectory.size(), scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    ASSERT_EQ(run.trajectory[i].timestamp, scans[i].timestamp) << "scan " << i;
    ASSERT_TRUE(Finite(run.trajectory[i].pose)) << "scan " << i << ": " << run.trajectory[i].pose;
  }
}

/// Error of the motion from pose a to pose b of `t` against the same motion in `truth`.
Pose2 RelativeError(const Trajectory& t, const Trajectory& truth, std::size_t a, std::size_t b) {
  return truth[a].pose.between(truth[b].pose).between(t[a].pose.between(t[b].pose));
}

sim::SimulationResult SimulateOffice(std::size_t max_scans, std::uint64_t seed) {
  sim::SimulationOptions options;
  options.seed = seed;
  options.max_scans = max_scans;
  return sim::Simulate(sim::BuiltinWorld("office"), options);
}

// ---------------------------------------------------------------------------------------------
// (a) Spinning on the spot.

struct Sequence {
  std::vector<LaserScan> scans;
  Trajectory truth;
};

/// A log taken along `truth` (T_world_robot, sensor at the robot's origin): scans ray-cast
/// from the true poses with the simulator's lidar model, odometry from its noise model with its
/// default biases (1 % short on rotation), starting at the true first pose so that the
/// estimate and the truth share a frame.
Sequence LogAlong(const sim::World& world, Trajectory truth, std::uint64_t seed) {
  sim::Rng odom_rng(sim::StreamSeed(seed, 1));
  const std::vector<Pose2> odom =
      sim::SimulateOdometry(truth, sim::OdometryNoise{}, odom_rng, truth.front().pose);
  const sim::RayCaster caster(world);
  const sim::LidarOptions lidar;
  sim::Rng lidar_rng(sim::StreamSeed(seed, 2));
  Sequence seq;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    LaserScan s;
    s.timestamp = truth[k].timestamp;
    s.angle_min = lidar.angle_min;
    s.angle_increment = lidar.angle_increment;
    s.max_range = lidar.max_range;
    s.ranges = sim::SimulateScan(caster, truth[k].pose, lidar, lidar_rng);
    s.pose = s.odometry = odom[k];
    s.sensor = "FLASER";
    seq.scans.push_back(std::move(s));
  }
  seq.truth = std::move(truth);
  return seq;
}

/// Turning on the spot at `rate` rad/s for `turns` full turns, scanned at 10 Hz.
Trajectory SpinOnTheSpot(const Pose2& start, double rate, double turns) {
  const double hz = 10.0;
  const auto steps = static_cast<std::size_t>(std::ceil(turns * 2.0 * kPi / rate * hz));
  Trajectory truth;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / hz;
    truth.push_back({1e8 + t, Pose2(start.translation(), start.theta() + rate * t)});
  }
  return truth;
}

double HeadingError(const Pose2& estimate, const Pose2& truth) {
  return std::abs(NormalizeAngle(estimate.theta() - truth.theta()));
}

/// Tolerances: the largest errors over all scans measured on 2026-12-13 (HEAD 296cf0f and the
/// working tree of that day agreed to 1 mm / 0.5 mrad), with a margin of about 1.5x:
///   room       (4.2, 5.0), 0.7 rad/s, 2.5 turns: offset 0.022 m, heading 0.043 rad (odometry
///              0.144), 57 keyframes
///   room_fast  (4.2, 5.0), 2.0 rad/s, 3 turns:   offset 0.020 m, heading 0.032 rad (odometry
///              0.111), 48 keyframes
///   corridor   (12, 10) in the 2 m corridor:     offset 0.062 m, heading 0.059 rad (odometry
///              0.144), 57 keyframes
/// The heading error grows by about 0.017 rad per turn whatever odometry's bias (the same with
/// unbiased odometry): nothing closes the loop on the spot, since loop closure asks for
/// LoopClosureOptions::min_path_distance of travel.
struct SpinCase {
  const char* name;
  double x, y;  ///< m, the spot in the office world
  double rate;  ///< rad/s
  double turns;
  double max_offset;   ///< m from the spot, every scan
  double max_heading;  ///< rad, every scan
};

class PipelineSpin : public ::testing::TestWithParam<SpinCase> {};

TEST_P(PipelineSpin, StaysOnTheSpotAndFollowsTheHeading) {
  const SpinCase& c = GetParam();
  const Sequence seq = LogAlong(sim::BuiltinWorld("office"),
                                SpinOnTheSpot(Pose2(c.x, c.y, 0.3), c.rate, c.turns), 11);
  const PipelineConfig config = DefaultPipelineConfig();
  const RunResult run = RunPipeline(seq.scans, config);
  ExpectOneFinitePosePerScan(run, seq.scans);

  double max_offset = 0.0, max_heading = 0.0, max_odom_heading = 0.0;
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    const Pose2& truth = seq.truth[i].pose;
    max_offset =
        std::max(max_offset, (run.trajectory[i].pose.translation() - truth.translation()).norm());
    max_heading = std::max(max_heading, HeadingError(run.trajectory[i].pose, truth));
    max_odom_heading = std::max(max_odom_heading, HeadingError(seq.scans[i].odometry, truth));
  }
  std::cout << c.name << ": max offset " << max_offset << " m, max heading error " << max_heading
            << " rad (odometry " << max_odom_heading << "), " << run.stats.keyframes
            << " keyframes\n";
  EXPECT_LT(max_offset, c.max_offset);
  EXPECT_LT(max_heading, c.max_heading);
  // Odometry is biased on rotation; scan matching must do clearly better (measured 0.29-0.41).
  EXPECT_LT(max_heading, 0.6 * max_odom_heading);
  EXPECT_EQ(run.stats.tracking_icp_failures, 0u);

  // Keyframes by angle: consecutive keyframes lie less than min_translation apart and at least
  // min_rotation apart in heading, as many as the turning allows.
  const auto& nodes = run.graph.nodes();
  ASSERT_EQ(nodes.size(), run.stats.keyframes);
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    const Pose2 step = nodes[k - 1].pose.between(nodes[k].pose);
    EXPECT_LT(step.translation().norm(), config.keyframes.min_translation) << "keyframe " << k;
    EXPECT_GE(std::abs(step.theta()), config.keyframes.min_rotation - 1e-3) << "keyframe " << k;
  }
  const double turned = c.turns * 2.0 * kPi, per_scan = c.rate / 10.0;
  EXPECT_GE(static_cast<double>(nodes.size()), turned / (config.keyframes.min_rotation + per_scan));
  EXPECT_LE(static_cast<double>(nodes.size()), turned / config.keyframes.min_rotation + 1.0);
}

INSTANTIATE_TEST_SUITE_P(Office, PipelineSpin,
                         ::testing::Values(SpinCase{"room", 4.2, 5.0, 0.7, 2.5, 0.04, 0.065},
                                           SpinCase{"room_fast", 4.2, 5.0, 2.0, 3.0, 0.04, 0.05},
                                           SpinCase{"corridor", 12.0, 10.0, 0.7, 2.5, 0.10, 0.09}),
                         [](const auto& info) { return std::string(info.param.name); });

/// Odometry that glitches during a fast spin (one scan's heading step off, the next one's
/// catching up, as on ACES's corner spins) starts ICP outside its basin. Tracking searches
/// such a poor match again with the correlative matcher (TrackingRecoveryOptions) and keeps the
/// heading; without the re-search the error stays in the trajectory. In this small room ICP's
/// basin is wider than in ACES's hall (0.3 rad there): the glitch is 0.45 rad. Measured
/// 2026-12-13: +0.45 rad 0.032 rad with the re-search, 0.105 without; -0.45 rad 0.007 / 0.32.
TEST(PipelineSpinGlitch, PoorMatchIsSearchedAgainAndTheHeadingKept) {
  Sequence seq = LogAlong(sim::BuiltinWorld("office"),
                          SpinOnTheSpot(Pose2(4.2, 5.0, 0.3), 2.0, 1.0), 11);
  const std::size_t glitch = 20;
  for (double offset : {0.45, -0.45}) {
    Sequence s = seq;
    s.scans[glitch].odometry = s.scans[glitch].odometry * Pose2(0.0, 0.0, offset);
    s.scans[glitch].pose = s.scans[glitch].odometry;
    auto max_heading_error = [&](const RunResult& run) {
      double e = 0.0;
      for (std::size_t i = 0; i < s.scans.size(); ++i) {
        e = std::max(e, HeadingError(run.trajectory[i].pose, s.truth[i].pose));
      }
      return e;
    };
    PipelineConfig config = DefaultPipelineConfig();
    const RunResult with = RunPipeline(s.scans, config);
    config.tracking_recovery.enabled = false;
    const RunResult without = RunPipeline(s.scans, config);
    ExpectOneFinitePosePerScan(with, s.scans);
    std::cout << "glitch " << offset << " rad: max heading error " << max_heading_error(with)
              << " rad with the re-search (" << with.stats.tracking_researched << " searched, "
              << with.stats.tracking_recovered << " recovered), " << max_heading_error(without)
              << " without\n";
    EXPECT_GE(with.stats.tracking_recovered, 1u) << offset;
    EXPECT_EQ(without.stats.tracking_researched, 0u) << offset;
    // The same bound as the undisturbed fast spin (room_fast above), and the premise: without
    // the re-search the glitch is outside ICP's basin and a large error remains.
    EXPECT_LT(max_heading_error(with), 0.05) << offset;
    EXPECT_GT(max_heading_error(without), 0.08) << offset;
  }
}

// ---------------------------------------------------------------------------------------------
// (b) Most beams at max range, as in an open hall, for a stretch of the log.

/// Office, seed 7, 450 scans; over scans [150, 300) (15 s, 5.5 m of the tour, into room A1)
/// every beam but each keep_every-th reads "no return" (0: every beam). Measured 2026-12-13
/// (HEAD 296cf0f and that day's working tree; figures from HEAD), the error of the motion
/// across the stretch, scan 149 -> 300, against the truth, and odometry's:
///   90 % (keep 1 in 10, ~19 returns): 0.021 m / 0.015 rad (working tree 0.019 / 0.005);
///                                     odometry 0.070 m / 0.012 rad
///   95 % (keep 1 in 20, ~10 returns): 0.078 m / 0.008 rad (0.070 / 0.013); 22 scans below
///                                     ICP's 10 points, 27 more where ICP failed
///   100 %:                            0.024 m / 0.003 rad: odometry across the stretch, then
///                                     the first scan after it matched back onto the map
/// The bound: odometry's error plus 0.05 m / 0.015 rad (the 90 % heading is 0.004 rad worse
/// than odometry's).
struct SparseCase {
  const char* name;
  std::size_t keep_every;  ///< beams kept: every keep_every-th (0 = none)
};

class PipelineSparse : public ::testing::TestWithParam<SparseCase> {};

TEST_P(PipelineSparse, FewReturnsAreReportedAndNoWorseThanOdometry) {
  const SparseCase& c = GetParam();
  const std::size_t first = 150, last = 300;
  const auto sim = SimulateOffice(450, 7);
  std::vector<LaserScan> scans = sim.scans;
  for (std::size_t i = first; i < last; ++i) {
    for (std::size_t b = 0; b < scans[i].ranges.size(); ++b) {
      if (c.keep_every == 0 || b % c.keep_every != 0) {
        scans[i].ranges[b] = static_cast<float>(scans[i].max_range);
      }
    }
  }
  const PipelineConfig config = DefaultPipelineConfig();
  const RunResult run = RunPipeline(scans, config);
  ExpectOneFinitePosePerScan(run, scans);
  const PipelineStats& s = run.stats;
  std::cout << c.name << ": sparse " << s.sparse_scans << ", empty " << s.empty_scans
            << ", tracking failures " << s.tracking_icp_failures << Warnings(s) << "\n";

  // Every scan of the stretch, and none outside it, is reported: too few points to match
  // (placed by odometry) or matched on few returns.
  EXPECT_EQ(s.sparse_scans + s.empty_scans, last - first);
  if (s.sparse_scans > 0) {
    EXPECT_TRUE(HasWarning(s, "returns on fewer than 25%")) << Warnings(s);
  }
  if (s.empty_scans > 0) {
    EXPECT_TRUE(HasWarning(s, "too few valid points")) << Warnings(s);
  }
  EXPECT_GE(s.tracking_icp_failures, s.empty_scans);
  if (s.tracking_icp_failures > s.empty_scans) {
    EXPECT_TRUE(HasWarning(s, "tracking ICP failed")) << Warnings(s);
  }
  if (c.keep_every == 0) {
    // Nothing to match: the stretch is odometry's motion exactly.
    EXPECT_EQ(s.empty_scans, last - first);
    for (std::size_t i = first; i < last; ++i) {
      const Pose2 est = run.trajectory[first - 1].pose.between(run.trajectory[i].pose);
      const Pose2 odo = scans[first - 1].odometry.between(scans[i].odometry);
      ASSERT_TRUE(est.isApprox(odo, 1e-6)) << "scan " << i << ": " << est << " vs " << odo;
    }
  }

  const Pose2 slam = RelativeError(run.trajectory, sim.ground_truth, first - 1, last);
  const Pose2 odom = RelativeError(OdometryOf(scans), sim.ground_truth, first - 1, last);
  std::cout << "  across the stretch: " << slam.translation().norm() << " m, "
            << std::abs(slam.theta()) << " rad; odometry " << odom.translation().norm() << " m, "
            << std::abs(odom.theta()) << " rad\n";
  EXPECT_LT(slam.translation().norm(), odom.translation().norm() + 0.05);
  EXPECT_LT(std::abs(slam.theta()), std::abs(odom.theta()) + 0.015);
}

INSTANTIATE_TEST_SUITE_P(Office, PipelineSparse,
                         ::testing::Values(SparseCase{"ninety_percent", 10},
                                           SparseCase{"ninety_five_percent", 20},
                                           SparseCase{"all", 0}),
                         [](const auto& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// (c) Jumps in time: the logger paused.

/// The log with `gap` s added to the stamps of every scan after `at`, and the scans
/// (at, at + skip] left out: the robot moved meanwhile, so odometry jumps too.
struct Paused {
  std::vector<LaserScan> scans;
  Trajectory truth;
};
Paused PauseLog(const sim::SimulationResult& sim, std::size_t at, std::size_t skip, double gap) {
  Paused p;
  for (std::size_t i = 0; i < sim.scans.size(); ++i) {
    if (i > at && i <= at + skip) continue;
    p.scans.push_back(sim.scans[i]);
    p.truth.push_back(sim.ground_truth[i]);
    if (i > at) {
      p.scans.back().timestamp += gap;
      p.truth.back().timestamp += gap;
    }
  }
  return p;
}

/// A clock jump alone (600 s, robot standing) changes no estimate and is reported once; a 3 s
/// gap (Intel has them, up to 3.5 s) is reported only under a lower max_time_gap. Measured ATE
/// 0.058 m (HEAD 296cf0f) / 0.059 m (working tree) on 2026-12-13; bound 0.1 m.
TEST(PipelineTimeGap, ClockJumpAloneIsReportedAndChangesNoPose) {
  const auto sim = SimulateOffice(450, 7);
  Paused log = PauseLog(sim, 200, 0, 600.0);
  for (std::size_t i = 101; i < log.scans.size(); ++i) {  // and a 3 s gap before scan 101
    log.scans[i].timestamp += 3.0;
    log.truth[i].timestamp += 3.0;
  }
  const RunResult plain = RunPipeline(sim.scans);
  const RunResult run = RunPipeline(log.scans);
  ExpectOneFinitePosePerScan(run, log.scans);

  EXPECT_EQ(plain.stats.time_gaps, 0u);
  EXPECT_NEAR(plain.stats.longest_time_gap, 0.1, 1e-6);
  EXPECT_EQ(run.stats.time_gaps, 1u);
  EXPECT_NEAR(run.stats.longest_time_gap, 600.1, 1e-6);
  EXPECT_TRUE(HasWarning(run.stats, "time gaps between scans longer than 5 s (the first: 600.1 s"))
      << Warnings(run.stats);
  EXPECT_FALSE(HasWarning(plain.stats, "time gap")) << Warnings(plain.stats);
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    ASSERT_TRUE(run.trajectory[i].pose.isApprox(plain.trajectory[i].pose, 1e-9)) << "scan " << i;
  }
  const double ate = ComputeAte(run.trajectory, log.truth).translation.rmse;
  std::cout << "ATE " << ate << " m\n";
  EXPECT_LT(ate, 0.1);

  PipelineConfig strict = DefaultPipelineConfig();
  strict.input.max_time_gap = 2.0;
  const RunResult flagged = RunPipeline(log.scans, strict);
  EXPECT_EQ(flagged.stats.time_gaps, 2u);
  EXPECT_TRUE(HasWarning(flagged.stats, "longer than 2 s (the first: 3.1 s"))
      << Warnings(flagged.stats);
}

/// The robot driven 5 m straight down the bottom corridor while the logger was paused for
/// 600 s: odometry jumps by 5 m, tracking picks up from there. Measured 2026-12-13: the jump
/// 5.05 m, odometry's error over it 0.10 m / 0.027 rad, the estimate's 0.042 m / 0.003 rad
/// (HEAD 296cf0f; 0.016 m / 0.003 rad in that day's working tree); ATE 0.053 m (odometry
/// 0.052). Bounds 0.1 m / 0.015 rad, ATE 0.1 m.
/// Not every jump goes as well: cut after scan 250 for 100 scans (3.5 m and a 90 degree turn),
/// ICP locks on 0.58 m off with no failure or degeneracy flagged, ATE 0.28 m; the time-gap
/// warning is then the only sign. ICP starts from odometry's guess with an ordinary step's gates.
TEST(PipelineTimeGap, DrivenFiveMetresWhilePausedIsTrackedAndReported) {
  const auto sim = SimulateOffice(600, 7);
  const std::size_t at = 350;
  std::size_t skip = 0;
  const Eigen::Vector2d from = sim.ground_truth[at].pose.translation();
  while ((sim.ground_truth[at + skip + 1].pose.translation() - from).norm() < 5.0) ++skip;
  const Paused log = PauseLog(sim, at, skip, 600.0);
  const RunResult run = RunPipeline(log.scans);
  ExpectOneFinitePosePerScan(run, log.scans);

  EXPECT_EQ(run.stats.time_gaps, 1u);
  EXPECT_NEAR(run.stats.longest_time_gap, 600.0 + 0.1 * static_cast<double>(skip + 1), 1e-6);
  EXPECT_TRUE(HasWarning(run.stats, "time gaps between scans")) << Warnings(run.stats);

  const Pose2 jump = RelativeError(run.trajectory, log.truth, at, at + 1);
  const Pose2 odom_jump = RelativeError(OdometryOf(log.scans), log.truth, at, at + 1);
  const double ate = ComputeAte(run.trajectory, log.truth).translation.rmse;
  const double odom_ate = ComputeAte(OdometryOf(log.scans), log.truth).translation.rmse;
  std::cout << "jump of " << (from - log.truth[at + 1].pose.translation()).norm() << " m: error "
            << jump << " (odometry " << odom_jump << "), ATE " << ate << " m (odometry " << odom_ate
            << ")\n";
  EXPECT_LT(jump.translation().norm(), 0.1);
  EXPECT_LT(std::abs(jump.theta()), 0.015);
  EXPECT_LT(ate, 0.1);
}

}  // namespace
}  // namespace slam2d
