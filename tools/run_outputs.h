// SPDX-License-Identifier: MIT
// The map outputs of `slam2d run`: map.pgm + map.yaml (ROS map_server) and map.png.
#pragma once

#include <string>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d::tools {

struct MapOutputOptions {
  double resolution = 0.05;     ///< m per cell
  bool keyframes_only = false;  ///< map keyframe scans only (default: every scan)
  double max_range = 30.0;      ///< m; longer readings clear free space but mark nothing
};

/// Builds the occupancy grid from `scans` at the poses of `trajectory` (same order) and writes
/// OUTDIR/map.pgm, map.yaml and map.png (trajectory in blue, loop closures in red).
void WriteRunMaps(const std::string& outdir, const SlamPipeline& pipeline,
                  const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                  const MapOutputOptions& options);

}  // namespace slam2d::tools
