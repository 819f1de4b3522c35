// SPDX-License-Identifier: MIT
// What the pipeline tests share: a whole run over a scan sequence, and the odometry trajectory.
#pragma once

#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose_graph.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d::testing {

struct RunResult {
  Trajectory trajectory;
  PipelineStats stats;
  std::size_t closures = 0;
  PoseGraph graph;
};

/// Every scan through a fresh pipeline, then Finish().
inline RunResult RunPipeline(const std::vector<LaserScan>& scans,
                             const PipelineConfig& config = DefaultPipelineConfig()) {
  SlamPipeline pipeline(config);
  for (const LaserScan& s : scans) pipeline.AddScan(s);
  pipeline.Finish();
  return {pipeline.trajectory(), pipeline.stats(), pipeline.loop_closures().size(),
          pipeline.graph()};
}

/// The scans' odometry poses as a trajectory (the baseline SLAM must beat).
inline Trajectory OdometryOf(const std::vector<LaserScan>& scans) {
  Trajectory t;
  for (const LaserScan& s : scans) t.push_back({s.timestamp, s.odometry});
  return t;
}

}  // namespace slam2d::testing
