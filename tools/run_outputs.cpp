// SPDX-License-Identifier: MIT
#include "run_outputs.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "map_check.h"
#include "slam2d/config/stats_fields.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/tiled_occupancy_grid.h"

namespace slam2d::tools {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

void WriteMaps(const std::string& outdir, std::size_t count,
               const std::function<void(std::size_t, LaserScan&, Pose2&)>& get,
               const std::vector<Eigen::Vector2d>& path, const std::vector<Segment2d>& loops,
               const MapOutputOptions& options, const MapConsistency* consistency) {
  OccupancyGridOptions grid_options;
  grid_options.resolution = options.resolution;
  grid_options.max_range = options.max_range;
  // Two passes over the scans: the bounds (the cells' layout), then the ray casting.
  LaserScan scan;
  Pose2 pose;
  ScanBoundsBuilder bounds(grid_options);
  for (std::size_t i = 0; i < count; ++i) {
    get(i, scan, pose);
    bounds.Add(pose, scan);
  }
  TiledOccupancyGrid grid = bounds.empty() ? TiledOccupancyGrid(grid_options)
                                           : TiledOccupancyGrid(grid_options, bounds.bounds());
  for (std::size_t i = 0; i < count; ++i) {
    get(i, scan, pose);
    grid.InsertScan(pose, scan);
  }
  const MapRows map = grid.Rows();
  const std::filesystem::path out(outdir);
  WriteMapPgmYaml((out / "map").string(), map);
  MapPngOptions png;
  png.scale = map.width * map.height < 1000 * 1000 ? 2 : 1;
  WriteMapPng((out / "map.png").string(), map, path, loops, png);
  if (consistency != nullptr) {
    WriteMapConsistencyPng((out / "map_consistency.png").string(), map, *consistency);
  }
}

LaserScan ScanOfView(const RangeView& view) {
  LaserScan scan;
  scan.angle_min = view.angle_min;
  scan.angle_increment = view.angle_increment;
  scan.ranges = view.ranges;
  scan.sensor_offset = view.T_robot_sensor;
  return scan;
}

void WriteRunMaps(const std::string& outdir, const SlamPipeline& pipeline,
                  const CompactScans& scans, const Trajectory& trajectory,
                  const MapOutputOptions& options) {
  const std::size_t earlier = pipeline.resumed_keyframes();
  std::vector<std::size_t> mapped;  // the scans drawn, in order
  if (options.keyframes_only) {
    for (std::size_t n = earlier; n < pipeline.graph().numNodes(); ++n) {
      mapped.push_back(pipeline.keyframe_scan_index(n));
    }
  } else {
    for (std::size_t i = 0; i < scans.size(); ++i) mapped.push_back(i);
  }
  std::vector<Eigen::Vector2d> path;
  path.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) path.push_back(p.pose.translation());
  std::vector<Segment2d> loops;
  const PoseGraph& g = pipeline.graph();
  for (const LoopClosure& c : pipeline.loop_closures()) {
    loops.emplace_back(g.node(c.from).pose.translation(), g.node(c.to).pose.translation());
  }
  WriteMaps(
      outdir, earlier + mapped.size(),
      [&](std::size_t i, LaserScan& scan, Pose2& pose) {
        if (i < earlier) {  // node i is keyframe i
          scan = ScanOfView(pipeline.keyframe_view(i));
          pose = g.nodes()[i].pose;
          return;
        }
        scans.Get(mapped[i - earlier], &scan);
        pose = trajectory[mapped[i - earlier]].pose;
      },
      path, loops, options, options.map_consistency_png ? &pipeline.map_consistency() : nullptr);
}

std::vector<std::string> RunWarnings(const PipelineStats& stats, const RunReport& run) {
  std::vector<std::string> warnings = stats.warnings;
  if (run.bad_lines > 0) warnings.push_back(std::to_string(run.bad_lines) + " bad lines skipped");
  if (run.map_consistency != nullptr) {
    for (std::string& w : MapConsistencyWarnings(*run.map_consistency)) {
      warnings.push_back(std::move(w));
    }
  }
  return warnings;
}

std::optional<double> RealTimeFactor(double log_s, double wall_s) {
  if (!(log_s > 0.0) || !(wall_s > 0.0) || !std::isfinite(log_s)) return std::nullopt;
  return log_s / wall_s;
}

void WriteRunReport(const std::string& path, const PipelineStats& s, const RunReport& run) {
  nlohmann::json j;
  for (const StatsField& f : PipelineStatsFields()) {
    nlohmann::json& group = f.group.empty() ? j : j[std::string(f.group)];
    std::visit([&](auto member) { group[std::string(f.key)] = s.*member; }, f.member);
  }
  j["input"] = run.input;
  j["input_format"] = run.input_format;
  if (!run.input_compression.empty()) j["input_compression"] = run.input_compression;
  if (run.input_is_bag) {
    const BagReadOptions& t = run.input_topics;
    j["input_topics"] = {{"scan_topic", t.scan_topic},
                         {"odometry", !t.odom_topic.empty()  ? t.odom_topic
                                      : !t.odom_frame.empty() ? std::string("tf")
                                                              : std::string("none")},
                         {"odom_frame", t.odom_frame},
                         {"base_frame", t.base_frame}};
  }
  j["config"] = run.config;
  if (run.resume) {
    const RunReport::Resume& r = *run.resume;
    j["resume"] = {{"session", r.session},
                   {"session_keyframes", r.keyframes},
                   {"start_scan", r.start_scan},
                   {"start_pose", {{"x", r.T_map_start.x()}, {"y", r.T_map_start.y()},
                                   {"theta", r.T_map_start.theta()}}},
                   {"closures_to_session", r.closures_to_session}};
  }
  j["partial"] = run.partial;
  if (run.partial) {
    j["partial_reason"] = "interrupted by a signal: the result covers the scans read so far";
  }
  const std::vector<double>& ms = s.optimization_ms;
  j["reoptimizations"]["median_ms"] = Median(ms);
  j["reoptimizations"]["p95_ms"] = Percentile(ms, 0.95);
  j["reoptimizations"]["max_ms"] = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  // The search region's reach: its radius and correlative window, median and largest.
  for (const auto& [key, values] : {std::pair{"search_radius_m", &s.loop_search_radii},
                                    std::pair{"correlative_window_m", &s.loop_linear_windows}}) {
    const std::vector<double> v(values->begin(), values->end());
    j["loop_closures"][key] = {{"median", Median(v)},
                               {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
  }
  j["time_s"]["read"] = run.read_s;
  j["time_s"]["map"] = run.map_s;
  j["time_s"]["total_wall"] = run.wall_s;
  j["log_duration_s"] =
      run.log_duration_s > 0.0 ? nlohmann::json(run.log_duration_s) : nlohmann::json(nullptr);
  j["log_stamp_span_s"] = s.last_timestamp - s.first_timestamp;
  const std::optional<double> rtf = RealTimeFactor(run.log_duration_s, run.wall_s);
  j["real_time_factor"] = rtf ? nlohmann::json(*rtf) : nlohmann::json(nullptr);
  j["peak_memory_mb"] = run.peak_memory_mb;
  j["input_issues"]["bad_lines_skipped"] = run.bad_lines;
  j["input_issues"]["examples"] = run.bad_examples;
  if (run.map_consistency != nullptr) {
    j["map_consistency"] = MapConsistencyJson(*run.map_consistency, run.keyframe_stamps);
  }
  j["warnings"] = RunWarnings(s, run);
  WriteFileAtomically(path, [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

}  // namespace slam2d::tools
