// SPDX-License-Identifier: MIT
#include "run_outputs.h"

#include <filesystem>

#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/occupancy_grid.h"

namespace slam2d::tools {

void WriteRunMaps(const std::string& outdir, const SlamPipeline& pipeline,
                  const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                  const MapOutputOptions& options) {
  std::vector<PosedScan> posed;
  if (options.keyframes_only) {
    for (std::size_t n = 0; n < pipeline.graph().numNodes(); ++n) {
      const std::size_t i = pipeline.keyframe_scan_index(n);
      posed.push_back({trajectory[i].pose, scans[i]});
    }
  } else {
    posed.reserve(scans.size());
    for (std::size_t i = 0; i < scans.size(); ++i) posed.push_back({trajectory[i].pose, scans[i]});
  }
  OccupancyGridOptions grid_options;
  grid_options.resolution = options.resolution;
  grid_options.max_range = options.max_range;
  const MapImage map = BuildOccupancyGrid(posed, grid_options).ToMapImage();
  const std::filesystem::path out(outdir);
  WriteMapPgmYaml((out / "map").string(), map);

  std::vector<Eigen::Vector2d> path;
  path.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) path.push_back(p.pose.translation());
  std::vector<Segment2d> loops;
  const PoseGraph& g = pipeline.graph();
  for (const LoopClosure& c : pipeline.loop_closures()) {
    loops.emplace_back(g.node(c.from).pose.translation(), g.node(c.to).pose.translation());
  }
  MapPngOptions png;
  png.scale = map.width * map.height < 1000 * 1000 ? 2 : 1;
  WriteMapPng((out / "map.png").string(), map, path, loops, png);
}

}  // namespace slam2d::tools
