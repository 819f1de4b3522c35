// SPDX-License-Identifier: MIT
// The whole pipeline on simulated worlds with exact ground truth, and on degraded input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "pipeline_test_util.h"
#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/eval/loop_closure_quality.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

sim::SimulationResult SimulateWorld(const std::string& world, std::size_t max_scans,
                                    std::uint64_t seed, sim::SimulationOptions options = {}) {
  options.seed = seed;
  options.max_scans = max_scans;
  return sim::Simulate(sim::BuiltinWorld(world), options);
}

using testing::OdometryOf;
using testing::RunPipeline;
using testing::RunResult;

struct ShippedRun {
  std::vector<LaserScan> scans;
  Trajectory ground_truth;
};

ShippedRun ReadShipped(const std::string& name) {
  const auto dir = testing::SourcePath("data/" + name);
  ShippedRun run;
  CarmenReader reader((dir / "log.clf.gz").string());
  while (auto record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) run.scans.push_back(*scan);
  }
  run.ground_truth = ReadTum((dir / "groundtruth.tum").string());
  return run;
}

/// The shipped datasets (the README's main job runs on office) against their exact ground
/// truth. Tolerances: measured ATE RMSE with the defaults on 2026-12-13 (office 0.042 m,
/// corridor 0.146 m, building 0.088 m; odometry 0.72, 1.26, 2.51 m) with a margin. Loop
/// closures with EvaluateLoopClosures' defaults, measured 2026-12-13 at 296cf0f: precision
/// office 105/105, corridor 88/88 (81 partial), building 228/228, asserted at 99 %; keyframe
/// recall office 145/164 = 0.88, building 248/253 = 0.98; revisit recall office 9/10, building
/// 3/3, each less a margin (office two revisits, as 8/10 was also measured; building one). At
/// any heading keyframe recall was office 172/244 = 0.70, building 252/257.
/// The corridor, driven to the end and back, has no revisit within 90 degrees of heading (0/0:
/// its recall would be 1 by definition), so its recall is scored at any heading: measured
/// 2026-12-20 at ba8bf9f, 77/77 closures correct (74 partial), keyframe recall 271/276 = 0.98,
/// floor 0.95; revisit recall 1/1 (the drive back, found or not), floor 1.
struct ShippedCase {
  const char* name;
  double max_ate;              ///< m
  double min_gain_over_odom;   ///< odometry ATE / SLAM ATE at least this
  double min_closure_precision;
  double revisit_max_angle;  ///< rad; the recall floors below count revisits within it
  double min_keyframe_recall;
  double min_revisit_recall;
  double min_keyframe_recall_any_heading;
};

void PrintTo(const ShippedCase& c, std::ostream* os) { *os << c.name; }

constexpr double kQuarterTurn = std::numbers::pi / 2.0;  // EvaluateLoopClosures' default
constexpr double kHalfTurn = std::numbers::pi;           // any heading

class PipelineShipped : public ::testing::TestWithParam<ShippedCase> {};

TEST_P(PipelineShipped, BeatsOdometryWithinTolerance) {
  const ShippedCase& c = GetParam();
  const ShippedRun data = ReadShipped(c.name);
  const RunResult run = RunPipeline(data.scans);
  ASSERT_EQ(run.trajectory.size(), data.scans.size());  // every scan gets a pose
  for (std::size_t i = 0; i < data.scans.size(); ++i) {
    ASSERT_EQ(run.trajectory[i].timestamp, data.scans[i].timestamp);
  }
  const AteResult slam = ComputeAte(run.trajectory, data.ground_truth);
  const AteResult odom = ComputeAte(OdometryOf(data.scans), data.ground_truth);
  EXPECT_GT(run.closures, 0u);
  EXPECT_LT(slam.translation.rmse, c.max_ate) << "odometry ATE " << odom.translation.rmse;
  EXPECT_GT(odom.translation.rmse, c.min_gain_over_odom * slam.translation.rmse);

  // Loop closures against the exact ground truth, with the definitions and defaults of
  // EvaluateLoopClosures (partial corridor closures are scored across their axis only).
  LoopClosureQualityOptions scoring;
  scoring.revisit_max_angle = c.revisit_max_angle;
  const LoopClosureQuality q = EvaluateLoopClosures(run.graph, data.ground_truth, scoring);
  std::cout << c.name << ": loop closures " << q << "\n";
  for (const IncorrectClosure& w : q.incorrect) {
    std::cout << "  incorrect " << w.from << " -> " << w.to << ": " << w.translation_error << " m, "
              << w.rotation_error * 180.0 / 3.14159265358979 << " deg" << (w.partial ? " (partial)" : "")
              << "\n";
  }
  ASSERT_GT(q.closures, 0u);
  EXPECT_EQ(q.unscored, 0u);  // every keyframe has a true pose
  EXPECT_GE(q.precision, c.min_closure_precision);
  ASSERT_GT(q.revisit_keyframes, 0u);  // no floor on a ratio that is 1 by definition
  EXPECT_GE(q.keyframe_recall, c.min_keyframe_recall);
  EXPECT_GE(q.revisit_recall, c.min_revisit_recall);
  LoopClosureQualityOptions any_heading;
  any_heading.revisit_max_angle = std::numbers::pi;
  const LoopClosureQuality qa = EvaluateLoopClosures(run.graph, data.ground_truth, any_heading);
  std::cout << c.name << ": at any heading " << qa << "\n";
  EXPECT_GE(qa.keyframe_recall, c.min_keyframe_recall_any_heading);
}

INSTANTIATE_TEST_SUITE_P(
    Data, PipelineShipped,
    ::testing::Values(ShippedCase{"office", 0.10, 5.0, 0.99, kQuarterTurn, 0.85, 0.7, 0.65},
                      ShippedCase{"corridor", 0.30, 3.0, 0.99, kHalfTurn, 0.95, 1.0, 0.95},
                      ShippedCase{"building", 0.25, 8.0, 0.99, kQuarterTurn, 0.95, 0.66, 0.95}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PipelineSim, CorridorMatchesAreFlaggedDegenerate) {
  const auto sim = SimulateWorld("corridor", 800, 5);
  const RunResult run = RunPipeline(sim.scans);
  ASSERT_EQ(run.trajectory.size(), sim.scans.size());
  EXPECT_GT(run.stats.degenerate_matches, 0u);
  const AteResult slam = ComputeAte(run.trajectory, sim.ground_truth);
  const AteResult odom = ComputeAte(OdometryOf(sim.scans), sim.ground_truth);
  // Along the corridor only odometry constrains the motion: no worse than it, within margin.
  EXPECT_LT(slam.translation.rmse, 1.5 * odom.translation.rmse + 0.05);
}

/// Path length over every tenth scan (the steps between them are metres of corridor, so the
/// scan-to-scan jitter does not add up).
double PathLength(const Trajectory& t) {
  double length = 0.0;
  for (std::size_t i = 10; i < t.size(); i += 10) {
    length += (t[i].pose.translation() - t[i - 10].pose.translation()).norm();
  }
  return length;
}

TEST(PipelineSim, GoodMatchesPolishedAgainKeepTheTrackedLength) {
  // The building world's long corridors, tracking alone (no loop closure to hide drift): the
  // polish's point-to-point term pulls every step towards no motion; a good match polished
  // again with the lighter weight (TrackingPolishOptions) keeps most of the length.
  const auto sim = SimulateWorld("building", 3000, 3);
  PipelineConfig config = DefaultPipelineConfig();
  config.loop_closure.enabled = false;
  config.tracking_polish.good_match_point_to_point_weight = 0.1;
  const RunResult polished = RunPipeline(sim.scans, config);
  config.tracking_polish.good_match_point_to_point_weight = -1.0;
  const RunResult once = RunPipeline(sim.scans, config);
  const double truth = PathLength(sim.ground_truth);
  const double ratio_polished = PathLength(polished.trajectory) / truth;
  const double ratio_once = PathLength(once.trajectory) / truth;
  std::printf("tracked length / true length over %.0f m: polished again %.4f, once %.4f\n", truth,
              ratio_polished, ratio_once);
  EXPECT_GT(polished.stats.tracking_polished_again, sim.scans.size() / 2);
  EXPECT_EQ(once.stats.tracking_polished_again, 0u);
  EXPECT_LT(std::abs(ratio_polished - 1.0), std::abs(ratio_once - 1.0));
  EXPECT_LT(std::abs(ratio_polished - 1.0), 0.005);
}

TEST(PipelineDegraded, NoUsableScanIsAClearError) {
  SlamPipeline pipeline;
  LaserScan empty;
  empty.timestamp = 1.0;
  empty.angle_min = -1.5;
  empty.angle_increment = 0.01;
  empty.max_range = 30.0;
  empty.ranges.assign(300, 30.0f);  // all "no return"
  pipeline.AddScan(empty);
  EXPECT_THROW(pipeline.Finish(), Error);
}

TEST(PipelineDegraded, BackwardsTimestampsBeamChangesAndEmptyScansAreReported) {
  auto sim = SimulateWorld("office", 200, 4);
  std::vector<LaserScan> scans = sim.scans;
  std::swap(scans[50].timestamp, scans[51].timestamp);  // one step backwards
  scans[60].ranges.resize(scans[60].ranges.size() / 2);  // a different beam count
  std::fill(scans[70].ranges.begin(), scans[70].ranges.end(), static_cast<float>(scans[70].max_range));
  const RunResult run = RunPipeline(scans);
  ASSERT_EQ(run.trajectory.size(), scans.size());
  EXPECT_EQ(run.stats.timestamps_backwards, 1u);
  EXPECT_GE(run.stats.beam_count_changes, 1u);
  EXPECT_EQ(run.stats.empty_scans, 1u);
  EXPECT_GE(run.stats.warnings.size(), 3u);
  for (const StampedPose& p : run.trajectory) {
    ASSERT_TRUE(std::isfinite(p.pose.x()) && std::isfinite(p.pose.y()) && std::isfinite(p.pose.theta()));
  }
}

TEST(PipelineDegraded, StandingStillMakesNoKeyframes) {
  auto sim = SimulateWorld("office", 30, 6);
  std::vector<LaserScan> scans;
  for (int k = 0; k < 300; ++k) {
    LaserScan s = sim.scans.front();
    s.timestamp += 0.1 * k;
    scans.push_back(s);
  }
  const RunResult run = RunPipeline(scans);
  EXPECT_EQ(run.stats.keyframes, 1u);
  for (const StampedPose& p : run.trajectory) EXPECT_TRUE(p.pose.isApprox(scans.front().odometry, 1e-3));
}

TEST(PipelineSim, APersonWalkingWithTheRobotIsLeftOutOfTracking) {
  // Along the corridor world (no feature along its axis) a person joins the robot after 20 s
  // and walks beside it (LidarOptions::follower): the one thing that fixes the motion along
  // the axis, and it fixes it to none. Tracking alone: with the dynamic filter the person's
  // points are seen where the earlier keyframes saw through, are left out, and the motion
  // along the axis comes from odometry; without it tracking stops with the person.
  sim::SimulationOptions options;
  options.lidar.follower = true;
  options.lidar.follower_offset = {1.2, 0.6};
  options.follower_after = 20.0;
  const auto sim = SimulateWorld("corridor", 1200, 5, options);
  PipelineConfig config = DefaultPipelineConfig();
  config.loop_closure.enabled = false;
  const RunResult filtered = RunPipeline(sim.scans, config);
  config.dynamic_filter.enabled = false;
  const RunResult unfiltered = RunPipeline(sim.scans, config);
  const double truth = PathLength(sim.ground_truth);
  const double ratio_filtered = PathLength(filtered.trajectory) / truth;
  const double ratio_unfiltered = PathLength(unfiltered.trajectory) / truth;
  std::printf(
      "tracked length / true length over %.0f m: filtered %.4f (%zu points left out), "
      "unfiltered %.4f\n",
      truth, ratio_filtered, filtered.stats.moved_points, ratio_unfiltered);
  EXPECT_EQ(unfiltered.stats.moved_points, 0u);
  // The person is some 10 points a scan on the 1000 scans after it joined.
  EXPECT_GT(filtered.stats.moved_points, 5000u);
  EXPECT_LT(std::abs(ratio_filtered - 1.0), 0.02);
  EXPECT_LT(ratio_unfiltered, 0.5);
}

}  // namespace
}  // namespace slam2d
