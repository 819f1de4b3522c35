// SPDX-License-Identifier: MIT
// The outputs of `slam2d run` besides the trajectory and the graph: map.pgm + map.yaml (ROS
// map_server) and map.png, and report.json.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slam2d/core/bag_read_options.h"
#include "slam2d/core/compact_scans.h"
#include "slam2d/core/laser_scan.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/map_consistency.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d::tools {

struct MapOutputOptions {
  double resolution = 0.05;          ///< m per cell
  bool keyframes_only = false;       ///< map keyframe scans only (default: every scan)
  double max_range = 30.0;           ///< m; longer readings clear free space but mark nothing
  bool map_consistency_png = false;  ///< also map_consistency.png (the pipeline's map check)
};

/// Builds the tiled occupancy grid from `scans` at the poses of `trajectory` (same order; laid
/// out over the bounds of what they touch, so cell for cell as BuildOccupancyGrid's) and
/// writes OUTDIR/map.pgm, map.yaml and map.png (trajectory in blue, loop closures in red), and
/// map_consistency.png when asked, each a row at a time from the tiles.
/// A resumed session's keyframes (SlamPipeline::resumed_keyframes) are drawn too, from their
/// range views at the graph's poses.
void WriteRunMaps(const std::string& outdir, const SlamPipeline& pipeline,
                  const CompactScans& scans, const Trajectory& trajectory,
                  const MapOutputOptions& options);

/// A keyframe's beams as a scan the map draws: its real returns (readings without one are NaN
/// in the view and trace nothing).
LaserScan ScanOfView(const RangeView& view);

/// The same for any `count` scans: get(i, scan, pose) gives the i-th scan and its pose (called
/// twice per scan: bounds, then ray casting). The PNG draws `path` in blue and `loops` in red.
void WriteMaps(const std::string& outdir, std::size_t count,
               const std::function<void(std::size_t, LaserScan&, Pose2&)>& get,
               const std::vector<Eigen::Vector2d>& path, const std::vector<Segment2d>& loops,
               const MapOutputOptions& options, const MapConsistency* consistency = nullptr);

/// The log's duration for the real-time factor: the time the scan stamps advance by steps of
/// at most `max_step` (the input check's time gap, s). A step back of at most max_step (stamps
/// out of order) is made up by the next steps forward before they count; a larger jump either
/// way (a corrupt stamp, a pause, an unset first stamp) counts nothing. Zero stamps give 0.
struct LogDuration {
  double max_step = 5.0;  ///< s
  double seconds = 0.0;
  double last = NAN;
  double owed = 0.0;  ///< s stepped back, to make up before steps forward count
  void Add(double stamp) {
    const double dt = stamp - last;
    last = stamp;
    if (!(std::abs(dt) <= max_step)) {  // a jump, or the first stamp
      owed = 0.0;
    } else if (dt < 0.0) {
      owed -= dt;
    } else {
      const double made_up = std::min(dt, owed);
      owed -= made_up;
      seconds += dt - made_up;
    }
  }
};

/// log_s / wall_s, or none ("n/a") when the log gives no duration or no time passed.
std::optional<double> RealTimeFactor(double log_s, double wall_s);

/// What the command adds to the pipeline's statistics in report.json.
struct RunReport {
  std::string input;                      ///< the log
  std::string input_format;               ///< LogReader::formatName(): "carmen_log", "mcap", ...
  std::string input_compression;          ///< a ROS 1 bag's chunks: "none", "bz2", "lz4"
  bool input_is_bag = false;
  /// The bag's topics and frames read: odom_topic "" is odometry from tf (odom_frame set) or
  /// none at all (odom_frame "" too).
  BagReadOptions input_topics;
  std::string config;                     ///< the config file, or "defaults"
  bool partial = false;                   ///< interrupted by a signal
  std::size_t bad_lines = 0;              ///< log lines skipped as unreadable
  std::vector<std::string> bad_examples;  ///< the first few of them
  double read_s = 0.0, map_s = 0.0, wall_s = 0.0;
  double log_duration_s = 0.0;  ///< LogDuration of the scans given to the pipeline
  double peak_memory_mb = 0.0;
  /// The pipeline's check of the map (none when switched off), with its keyframes' stamps.
  const MapConsistency* map_consistency = nullptr;
  std::vector<double> keyframe_stamps;
  std::optional<LaserGeometry> laser;  ///< the first scan's, for the session file
  /// With --resume: the session continued, its keyframes, the first scan placed in its map
  /// (the scans before it are not mapped) and where, and the closures to its keyframes.
  struct Resume {
    std::string session;
    std::size_t keyframes = 0;
    std::size_t start_scan = 0;
    Pose2 T_map_start;
    std::size_t closures_to_session = 0;
  };
  std::optional<Resume> resume;
};

/// The pipeline's warnings, the command's and the map check's.
std::vector<std::string> RunWarnings(const PipelineStats& stats, const RunReport& run);

/// Writes report.json at `path` (atomically): every PipelineStatsFields() entry under its
/// group and key, the re-optimisation latencies, the log's duration (null when the stamps give
/// none), its stamps' span, the real-time factor (null: n/a), and `run` (with map_consistency
/// when the check ran).
void WriteRunReport(const std::string& path, const PipelineStats& stats, const RunReport& run);

}  // namespace slam2d::tools
