// SPDX-License-Identifier: MIT
// A reduced large building whose drift before the first revisit is beyond the loop-closure
// search's fixed caps: the corridor at the revisit must be mapped once, not twice.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <variant>
#include <vector>

#include "pipeline_test_util.h"
#include "shared_data.h"
#include "slam2d/eval/alignment.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/carmen.h"
#include "slam2d/eval/loop_closure_quality.h"
#include "slam2d/eval/map_quality.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/lidar.h"
#include "slam2d/sim/simulator.h"
#include "slam2d/sim/world_raster.h"

namespace slam2d {
namespace {

/// tests/pipeline/large_world_reduced.txt: `bench/pipeline/make_large_world.py world 2
/// --width 260 --height 150 --cross 1 --loops 2 --start-at-junction`, a 260 m x 150 m building
/// (doors every 3-4 m, a parallel corridor each side of the main one); the robot drives the
/// 800 m ring from where a cross corridor meets it, then back through the main corridor:
/// 7,455 scans (`slam2d simulate --rate 5 --speed 1.0 --seed 1 --odom-rot-scale 0.985
/// --alpha1 0.004`). Odometry is 56 m and 40 deg off at the first revisit, 810 m on;
/// tracking alone (loop closure off) 5.84 m and 4.3 deg (make_large_world.py drift, measured
/// 2026-12-20): beyond the 3 m correlative window.
struct ReducedLargeWorld {
  sim::World world;
  Trajectory ground_truth;
  std::vector<LaserScan> scans;  ///< as `slam2d run` reads them from the simulated log
};

ReducedLargeWorld SimulateReducedLargeWorld() {
  ReducedLargeWorld out;
  out.world =
      sim::ReadWorld(testing::SourcePath("tests/pipeline/large_world_reduced.txt").string());
  sim::SimulationOptions options;  // as `slam2d simulate` sets them
  options.seed = 1;
  options.motion.rate_hz = 5.0;
  options.motion.max_speed = 1.0;
  options.odometry.rotation_scale = 0.985;
  options.odometry.alpha1 = 0.004;
  const sim::LidarOptions flaser = sim::FlaserLidar(options.lidar.beams, options.lidar.max_range);
  options.lidar.angle_min = flaser.angle_min;
  options.lidar.angle_increment = flaser.angle_increment;
  sim::SimulationResult result = sim::Simulate(out.world, options);
  // Through the log's text, whose readings and poses are rounded, so that the test sees what
  // `slam2d simulate` writes and `slam2d run` reads.
  const std::filesystem::path log = std::filesystem::temp_directory_path() /
                                    ("slam2d_large_world_" + std::to_string(::getpid()) + ".clf");
  WriteBytesAtomically(log.string(), sim::FormatCarmenLog(result, ""));
  CarmenReader reader(log.string());
  while (auto record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) out.scans.push_back(std::move(*scan));
  }
  std::filesystem::remove(log);
  out.ground_truth = std::move(result.ground_truth);
  return out;
}

/// The map of the scans whose true position lies within `radius` of the start, i.e. of the
/// first traversal there and of every later one, placed by the estimate aligned (SE(2), as
/// ATE) to the ground truth over those scans alone, against the world's true raster
/// (occupied cells match within `tolerance_cells`).
MapQuality MapAtTheStart(const ReducedLargeWorld& sim, const Trajectory& estimate, double radius,
                         int tolerance_cells) {
  Trajectory near_est, near_gt;
  std::vector<std::size_t> near;
  const Eigen::Vector2d start = sim.ground_truth.front().pose.translation();
  for (std::size_t i = 0; i < sim.ground_truth.size(); ++i) {
    if ((sim.ground_truth[i].pose.translation() - start).norm() > radius) continue;
    near.push_back(i);
    near_est.push_back(estimate[i]);
    near_gt.push_back(sim.ground_truth[i]);
  }
  const AteResult ate = ComputeAte(near_est, near_gt);
  const Trajectory aligned = TransformTrajectory(ate.T_gt_est, near_est);
  std::vector<PosedScan> scans;
  for (std::size_t k = 0; k < near.size(); ++k)
    scans.push_back({aligned[k].pose, sim.scans[near[k]]});
  const MapImage map = BuildOccupancyGrid(scans).ToMapImage();
  MapQualityOptions options;
  options.tolerance_cells = tolerance_cells;
  return CompareMaps(map, sim::RasterizeWorld(sim.world), options);
}

/// Loop closure must reach as far as the drift: with a fixed 8 m radius and 3 m window the
/// first revisit is not closed (or is closed to a look-alike door), and the corridor at the
/// start is mapped twice, metres apart. Judged by the occupied-cell precision of the map near
/// the start at a 0.10 m (2-cell) tolerance. Measured 2026-12-20 at 0.10 m: the defaults
/// (the calibrated search region with its context check) 0.9926, 929 closures all correct, ATE
/// 0.28 m; a fixed 8 m radius and 3 m window 0.069, 583 closures of which 16 incorrect, ATE
/// 4.12 m. The 0.05 m tolerance would fail the right map too, by its few centimetres of
/// residual error; the whole map is not the judge either: with every closure right, an 800 m
/// loop closed in few places keeps decimetres of bend far from the closures.
TEST(PipelineLargeWorld, CorridorAtTheFirstRevisitIsMappedOnce) {
  const ReducedLargeWorld sim = SimulateReducedLargeWorld();
  ASSERT_EQ(sim.scans.size(), 7455u);
  ASSERT_EQ(sim.ground_truth.size(), sim.scans.size());
  PipelineConfig config = DefaultPipelineConfig();
  const testing::RunResult run = testing::RunPipeline(sim.scans, config);
  ASSERT_EQ(run.trajectory.size(), sim.scans.size());
  const LoopClosureQuality q = EvaluateLoopClosures(run.graph, sim.ground_truth);
  const MapQuality near = MapAtTheStart(sim, run.trajectory, 30.0, 2);
  const AteResult ate = ComputeAte(run.trajectory, sim.ground_truth);
  std::cout << "reduced large world: loop closures " << q << "\nATE RMSE " << ate.translation.rmse
            << " m; map within 30 m of the start (0.10 m tolerance): " << near << "\n";
  EXPECT_GT(near.map_occupied, 2000u);  // the corridors at the start, seen on every pass
  EXPECT_GE(near.precision, 0.95) << near;
}

}  // namespace
}  // namespace slam2d
