// SPDX-License-Identifier: MIT
// The whole simulation: a tour through a world, lidar scans, noisy odometry, ground truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slam2d/core/carmen.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/sim/lidar.h"
#include "slam2d/sim/motion.h"
#include "slam2d/sim/odometry_model.h"
#include "slam2d/sim/relations_sampler.h"
#include "slam2d/sim/world.h"
#include "slam2d/sim/world_raster.h"

namespace slam2d::sim {

struct SimulationOptions {
  std::uint64_t seed = 1;
  MotionOptions motion;
  LidarOptions lidar;
  OdometryNoise odometry;
  RelationSamplingOptions relations;
  RasterOptions raster;
  double start_time =
      100000000.0;  ///< s, ipc timestamp of the first scan (15 significant digits with 6 decimals)
  std::size_t max_scans = 0;  ///< stop after this many scans (0 = the whole tour)
  double grid_cell = 1.0;     ///< m, ray-casting grid cell
  /// s after the first scan: the follower (LidarOptions::follower) joins the robot then.
  double follower_after = 0.0;
};

struct SimulationResult {
  std::vector<LaserScan> scans;          ///< FLASER scans: pose = odometry = noisy odometry pose
  std::vector<OdometryRecord> odometry;  ///< one ODOM per scan, same timestamp, written before it
  Trajectory ground_truth;               ///< T_world_robot at each scan's timestamp
  std::vector<Relation> relations;       ///< sampled from the ground truth
};

/// Runs the simulation. The random streams of odometry, lidar and relations are seeded
/// separately from `options.seed`, so e.g. changing the lidar noise leaves the odometry the
/// same. Timestamps are start_time + k / rate, rounded to the microsecond. Throws Error when
/// the world has no waypoints or the robot comes within 5 cm of a wall.
SimulationResult Simulate(const World& world, const SimulationOptions& options);

struct OutputOptions {
  bool gzip = true;            ///< log.clf.gz (deterministic gzip: no name, mtime 0) else log.clf
  std::string header_comment;  ///< extra '#' line in the log (e.g. the command line)
};

/// Writes, into `dir` (created if needed), each atomically: log.clf[.gz] (FLASER + ODOM),
/// groundtruth.tum, relations, groundtruth_map.pgm/.yaml (RasterizeWorld + WriteMapPgmYaml)
/// and world.txt (FormatWorld). Byte-deterministic for the same inputs.
void WriteSimulation(const std::string& dir, const World& world, const SimulationResult& result,
                     const SimulationOptions& options, const OutputOptions& output = {});

/// The text of the CARMEN log WriteSimulation writes (uncompressed).
std::string FormatCarmenLog(const SimulationResult& result, const std::string& header_comment);

/// Deterministic gzip (RFC 1952, zlib level 6, mtime 0, no file name) of `data`.
std::string GzipCompress(const std::string& data);

}  // namespace slam2d::sim

namespace slam2d::sim {

/// One line naming the world and every option that changes the output, e.g. for the log's
/// header comment ("world=office seed=1 beams=181 ..."); fixed formatting.
std::string DescribeSimulation(const std::string& world_name, const SimulationOptions& options);

/// Summary figures of a run.
struct SimulationStats {
  std::size_t scans = 0;
  double duration = 0.0;             ///< s
  double path_length = 0.0;          ///< m, ground truth
  double total_rotation = 0.0;       ///< rad, sum of |heading changes|, ground truth
  double final_drift = 0.0;          ///< m, |odometry end - truth end| after aligning the starts
  double final_heading_drift = 0.0;  ///< rad
  double no_return_fraction = 0.0;   ///< readings at max range
};
SimulationStats ComputeStats(const SimulationResult& result, double max_range);

}  // namespace slam2d::sim
