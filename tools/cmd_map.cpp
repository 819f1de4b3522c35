// SPDX-License-Identifier: MIT
// `slam2d map LOG [TRAJECTORY.tum] -o PREFIX`: an occupancy map from any log and trajectory.
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/pose_lookup.h"
#include "slam2d/core/tiled_occupancy_grid.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/alignment.h"
#include "slam2d/eval/trajectory_errors.h"

namespace slam2d::tools {
namespace {

struct MapCommandOptions {
  std::string log;
  std::string trajectory;
  std::string prefix;
  std::string graph;
  std::string sensor;
  std::string align_to;  ///< ground-truth TUM: align the trajectory to it before mapping
  bool poses_from_log = false;
  bool no_png = false;
  bool json = false;
  int png_scale = 1;
  double max_gap_s = 0.5;
  double keyframe_distance = 0.0;
  double keyframe_angle_deg = 0.0;
  OccupancyGridOptions grid;
  BagReadOptions bag;
};

struct Matched {
  std::vector<PosedScan> scans;
  std::size_t log_scans = 0;
  std::size_t exact = 0;
  std::size_t interpolated = 0;
  std::size_t unmatched = 0;
  std::size_t skipped_keyframe = 0;
  double first_scan_stamp = INFINITY, last_scan_stamp = -INFINITY;
};

/// Reads the log's scans in file order and gives each its pose: the log's own, or the
/// trajectory's at the scan's stamp. The trajectory is walked alongside the log so that a
/// per-scan trajectory of a log with non-monotonic stamps (Intel) matches one to one; other
/// stamps go through PoseLookup (exact, else interpolated within max_gap_s).
Matched MatchScans(const MapCommandOptions& o) {
  Trajectory trajectory;
  std::unique_ptr<PoseLookup> lookup;
  if (!o.poses_from_log) {
    trajectory = ReadTum(o.trajectory);
    if (trajectory.empty()) throw Error(o.trajectory + ": trajectory has no poses");
    if (!o.align_to.empty()) {
      // Map in the ground truth's frame (the SE(2) alignment of ATE), so the map can be
      // compared cell by cell with a ground-truth raster.
      const AteResult ate = ComputeAte(trajectory, ReadTum(o.align_to));
      trajectory = TransformTrajectory(ate.T_gt_est, trajectory);
    }
    lookup = std::make_unique<PoseLookup>(trajectory);
  }
  Matched m;
  LogReader reader(o.log, {.carmen = {}, .bag = o.bag});
  std::string sensor = o.sensor;
  std::size_t cursor = 0;
  std::optional<Pose2> last_inserted;
  while (auto record = reader.Next()) {
    auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr) continue;
    if (sensor.empty()) sensor = scan->sensor;  // the first laser of the log
    if (scan->sensor != sensor) continue;
    ++m.log_scans;
    m.first_scan_stamp = std::min(m.first_scan_stamp, scan->timestamp);
    m.last_scan_stamp = std::max(m.last_scan_stamp, scan->timestamp);
    std::optional<Pose2> pose;
    if (o.poses_from_log) {
      pose = scan->pose;
      ++m.exact;
    } else {
      // Walk forward a little from the cursor for an exact (microsecond) match.
      for (std::size_t j = cursor; j < trajectory.size() && j < cursor + 8; ++j) {
        if (std::abs(trajectory[j].timestamp - scan->timestamp) < 0.5e-6) {
          pose = trajectory[j].pose;
          cursor = j + 1;
          break;
        }
      }
      if (pose) {
        ++m.exact;
      } else if (lookup->HasExact(scan->timestamp)) {
        pose = lookup->At(scan->timestamp);
        ++m.exact;
      } else if ((pose = lookup->At(scan->timestamp, o.max_gap_s))) {
        ++m.interpolated;
      } else {
        ++m.unmatched;
        continue;
      }
    }
    if (last_inserted && (o.keyframe_distance > 0.0 || o.keyframe_angle_deg > 0.0)) {
      const Pose2 d = last_inserted->between(*pose);
      const bool moved = d.translation().norm() >= o.keyframe_distance &&
                         o.keyframe_distance > 0.0;
      const bool turned = std::abs(d.theta()) * 180.0 / std::numbers::pi >= o.keyframe_angle_deg &&
                          o.keyframe_angle_deg > 0.0;
      if (!moved && !turned) {
        ++m.skipped_keyframe;
        continue;
      }
    }
    last_inserted = pose;
    m.scans.push_back({*pose, std::move(*scan)});
  }
  if (m.log_scans == 0) throw Error(o.log + ": no laser scans in the log");
  if (m.scans.empty()) {
    std::ostringstream msg;
    msg << std::fixed << std::setprecision(6) << "no scan of " << o.log
        << " matches a pose of " << o.trajectory << ": scans span [" << m.first_scan_stamp << ", "
        << m.last_scan_stamp << "] s, the trajectory [" << lookup->frontStamp() << ", "
        << lookup->backStamp() << "] s (max interpolation gap " << o.max_gap_s << " s)";
    throw Error(msg.str());
  }
  return m;
}

std::vector<Segment2d> LoopClosureSegments(const std::string& graph_path) {
  std::vector<Segment2d> segments;
  if (graph_path.empty()) return segments;
  const GraphReadResult g = ReadGraph(graph_path);
  for (const Edge& e : g.graph.edges()) {
    if (e.kind != EdgeKind::kLoopClosure) continue;
    segments.emplace_back(g.graph.node(e.from).pose.translation(),
                          g.graph.node(e.to).pose.translation());
  }
  return segments;
}

void RunMap(const MapCommandOptions& o) {
  if (o.trajectory.empty() && !o.poses_from_log) {
    throw Error("map: give a TRAJECTORY (TUM) or --poses-from-log");
  }
  if (!o.trajectory.empty() && o.poses_from_log) {
    throw Error("map: give either a TRAJECTORY or --poses-from-log, not both");
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Matched m = MatchScans(o);
  const auto t1 = Clock::now();
  const std::clock_t cpu1 = std::clock();
  const TiledOccupancyGrid grid = BuildTiledOccupancyGrid(m.scans, o.grid);
  const MapRows map = grid.Rows();
  const double cpu_grid_ms = 1000.0 * static_cast<double>(std::clock() - cpu1) / CLOCKS_PER_SEC;
  const auto t2 = Clock::now();
  WriteMapPgmYaml(o.prefix, map);
  std::vector<Eigen::Vector2d> path;
  path.reserve(m.scans.size());
  for (const PosedScan& ps : m.scans) path.push_back(ps.T_world_robot.translation());
  if (!o.no_png) {
    MapPngOptions png;
    png.scale = o.png_scale;
    WriteMapPng(o.prefix + ".png", map, path, LoopClosureSegments(o.graph), png);
  }
  const auto t3 = Clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const std::size_t matched = m.exact + m.interpolated;
  const double coverage = static_cast<double>(matched) / static_cast<double>(m.log_scans);

  nlohmann::json j;
  j["log"] = o.log;
  j["trajectory"] = o.poses_from_log ? std::string("(log poses)") : o.trajectory;
  j["log_scans"] = m.log_scans;
  j["matched_exact"] = m.exact;
  j["matched_interpolated"] = m.interpolated;
  j["unmatched"] = m.unmatched;
  j["coverage"] = coverage;
  j["skipped_not_keyframe"] = m.skipped_keyframe;
  j["scans_inserted"] = grid.scansInserted();
  j["resolution_m"] = map.resolution;
  j["map_cells"] = {map.width, map.height};
  j["map_origin_m"] = {map.origin.x(), map.origin.y()};
  j["grid_memory_bytes"] = grid.memoryBytes();
  j["time_read_match_ms"] = ms(t0, t1);
  j["time_grid_ms"] = ms(t1, t2);
  j["cpu_grid_ms"] = cpu_grid_ms;
  j["time_write_ms"] = ms(t2, t3);
  j["outputs"] = {o.prefix + ".pgm", o.prefix + ".yaml"};
  if (!o.no_png) j["outputs"].push_back(o.prefix + ".png");
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else if (!Output().quiet) {
    std::cout << std::fixed << std::setprecision(1) << "matched " << matched << " of "
              << m.log_scans << " scans (" << 100.0 * coverage << "%: " << m.exact << " exact, "
              << m.interpolated << " interpolated, " << m.unmatched << " not covered by the trajectory";
    std::cout << "); inserted " << grid.scansInserted();
    if (m.skipped_keyframe != 0) std::cout << " (" << m.skipped_keyframe << " not keyframes)";
    std::cout << "\n"
              << "map " << map.width << " x " << map.height << " cells at "
              << std::setprecision(3) << map.resolution << " m, origin (" << map.origin.x()
              << ", " << map.origin.y() << ") m; grid " << std::setprecision(1)
              << grid.memoryBytes() / 1048576.0 << " MiB\n"
              << "time: read+match " << ms(t0, t1) << " ms, grid " << ms(t1, t2) << " ms (CPU "
              << cpu_grid_ms << " ms), write "
              << ms(t2, t3) << " ms\n"
              << "wrote " << o.prefix << ".pgm, " << o.prefix << ".yaml"
              << (o.no_png ? "" : ", " + o.prefix + ".png") << "\n";
  }
  if (m.unmatched != 0 && !o.json) {
    std::cerr << "slam2d map: warning: " << m.unmatched << " of " << m.log_scans
              << " scans have no pose in the trajectory and were left out\n";
  }
}

}  // namespace

void RegisterMapCommand(CLI::App& app) {
  auto o = std::make_shared<MapCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map", "Build an occupancy grid map (PGM + YAML for ROS map_server/nav2, and a PNG) from a "
             "log and a trajectory");
  cmd->add_option(
         "LOG", o->log,
         "CARMEN log (.clf/.log/.gfs.log, optionally .gz), ROS bag, MCAP file or rosbag2 folder")
      ->required();
  cmd->add_option("TRAJECTORY", o->trajectory,
                  "TUM trajectory; scans are matched by timestamp (exact, else interpolated)");
  cmd->add_option("-o,--output", o->prefix, "Output prefix: PREFIX.pgm, PREFIX.yaml, PREFIX.png")
      ->required();
  cmd->add_flag("--poses-from-log", o->poses_from_log,
                "Use the poses stored with the scans (GMapping-corrected in .gfs.log files)");
  cmd->add_option("--resolution", o->grid.resolution, "Cell size, m")->capture_default_str();
  cmd->add_option("--max-gap", o->max_gap_s,
                  "Largest trajectory gap to interpolate a scan's pose across, s")
      ->capture_default_str();
  cmd->add_option("--no-return-range", o->grid.no_return_free_range,
                  "How far a 'no return' beam clears free space, m (0 = not at all)")
      ->capture_default_str();
  cmd->add_option("--max-range", o->grid.max_range,
                  "Readings at or beyond this count as 'no return', m (0 = the sensor's maximum)")
      ->capture_default_str();
  cmd->add_option("--min-range", o->grid.min_range, "Shorter readings are ignored, m")
      ->capture_default_str();
  cmd->add_option("--keyframe-distance", o->keyframe_distance,
                  "Insert a scan only after moving this far since the last one, m (0 = all scans)")
      ->capture_default_str();
  cmd->add_option("--keyframe-angle", o->keyframe_angle_deg,
                  "... or after turning this much, degrees (0 = all scans)")
      ->capture_default_str();
  cmd->add_option("--align-to", o->align_to,
                  "Ground-truth TUM: align TRAJECTORY to it (SE(2), as ATE) before mapping")
      ->check(CLI::ExistingFile);
  cmd->add_option("--sensor", o->sensor, "Laser record type to use (default: the log's first)");
  cmd->add_option("--graph", o->graph,
                  "Pose graph (g2o/TORO) whose loop-closure edges are drawn in the PNG");
  cmd->add_option("--png-scale", o->png_scale, "PNG pixels per cell (1..16)")->capture_default_str();
  cmd->add_flag("--no-png", o->no_png, "Do not write PREFIX.png");
  cmd->add_flag("--json", o->json, "Print the summary as JSON");
  AddBagOptions(*cmd, o->bag);
  cmd->callback([o] { RunMap(*o); });
}

}  // namespace slam2d::tools
