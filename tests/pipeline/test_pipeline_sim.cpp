// SPDX-License-Identifier: MIT
// The whole pipeline on simulated worlds with exact ground truth, and on degraded input.
#include <gtest/gtest.h>

#include <cmath>

#include "slam2d/core/error.h"
#include "slam2d/core/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

sim::SimulationResult SimulateWorld(const std::string& world, std::size_t max_scans, std::uint64_t seed) {
  sim::SimulationOptions options;
  options.seed = seed;
  options.max_scans = max_scans;
  return sim::Simulate(sim::BuiltinWorld(world), options);
}

Trajectory OdometryTrajectory(const sim::SimulationResult& r) {
  Trajectory t;
  for (const LaserScan& s : r.scans) t.push_back({s.timestamp, s.odometry});
  return t;
}

struct RunResult {
  Trajectory trajectory;
  PipelineStats stats;
  std::size_t closures = 0;
};

RunResult RunPipeline(const std::vector<LaserScan>& scans, PipelineConfig config = DefaultPipelineConfig()) {
  SlamPipeline pipeline(config);
  for (const LaserScan& s : scans) pipeline.AddScan(s);
  pipeline.Finish();
  return {pipeline.trajectory(), pipeline.stats(), pipeline.loop_closures().size()};
}

TEST(PipelineSim, OfficeLoopsBeatOdometryByFar) {
  const auto sim = SimulateWorld("office", 1500, 3);
  const RunResult run = RunPipeline(sim.scans);
  ASSERT_EQ(run.trajectory.size(), sim.scans.size());  // every scan gets a pose
  for (std::size_t i = 0; i < sim.scans.size(); ++i) {
    ASSERT_EQ(run.trajectory[i].timestamp, sim.scans[i].timestamp);
  }
  const AteResult slam = ComputeAte(run.trajectory, sim.ground_truth);
  const AteResult odom = ComputeAte(OdometryTrajectory(sim), sim.ground_truth);
  EXPECT_GT(run.closures, 0u);
  // Stated tolerances: ATE RMSE below 10 cm and at least 3x better than raw odometry.
  EXPECT_LT(slam.translation.rmse, 0.10) << "odometry ATE " << odom.translation.rmse;
  EXPECT_LT(slam.translation.rmse * 3.0, odom.translation.rmse);
}

TEST(PipelineSim, CorridorIsDegenerateButDoesNotDiverge) {
  const auto sim = SimulateWorld("corridor", 800, 5);
  const RunResult run = RunPipeline(sim.scans);
  ASSERT_EQ(run.trajectory.size(), sim.scans.size());
  EXPECT_GT(run.stats.degenerate_matches, 0u);
  const AteResult slam = ComputeAte(run.trajectory, sim.ground_truth);
  const AteResult odom = ComputeAte(OdometryTrajectory(sim), sim.ground_truth);
  // Along the corridor only odometry constrains the motion: no worse than it, within margin.
  EXPECT_LT(slam.translation.rmse, 1.5 * odom.translation.rmse + 0.05);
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

}  // namespace
}  // namespace slam2d
