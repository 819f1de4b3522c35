// SPDX-License-Identifier: MIT
// The SLAM pipeline: wires the front end (ICP tracking, loop closure) to the back end.
#pragma once

#include <memory>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose_graph.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/map_consistency.h"
#include "slam2d/pipeline/pipeline_config.h"
#include "slam2d/pipeline/pipeline_observer.h"
#include "slam2d/pipeline/pipeline_stats.h"
#include "slam2d/session/session.h"

namespace slam2d {

/// An accepted loop closure, for reports and drawing.
struct LoopClosure {
  NodeId from, to;
  double inlier_ratio = 0.0;
  double rmse = 0.0;
  double chi2 = 0.0;  ///< Mahalanobis^2 against the estimate before it was added
};

/// Graph-based SLAM over a stream of laser scans (Grisetti et al. 2010): each scan is tracked
/// by ICP against a local map of recent keyframes, with odometry as the initial guess; every
/// keyframe becomes a node with a scan-match edge to the previous one; past keyframes near
/// the current pose are verified as loop closures and each accepted closure re-optimises the
/// graph incrementally. Scans are given in log order; every scan gets a pose, placed relative
/// to its keyframe so it follows the keyframe's optimised pose. Finish() then checks the map
/// against its own scans (CheckMapConsistency; it only reads).
class SlamPipeline {
 public:
  explicit SlamPipeline(PipelineConfig config = DefaultPipelineConfig());
  ~SlamPipeline();
  SlamPipeline(const SlamPipeline&) = delete;
  SlamPipeline& operator=(const SlamPipeline&) = delete;

  /// Installs an observer of the pipeline's decisions (not owned; nullptr removes it). It must
  /// outlive the calls to AddScan and Finish.
  void SetObserver(PipelineObserver* observer);
  /// Continues mapping a saved session (call before the first scan): its keyframes and graph
  /// come first, and the first usable scan given starts at `T_map_robot` in its map frame (a
  /// localisation of that scan, e.g. by Localizer), tied to the nearest keyframe with
  /// covariance `start_cov` ([x, y, theta] in the scan's frame). Loop closure then closes to
  /// the session's keyframes as to this run's; the graph, the trajectory (this run's scans)
  /// and MakeSession() are in the session's map frame. Throws slam2d::Error after a scan.
  void Resume(Session session, const Pose2& T_map_robot,
              const Eigen::Matrix3d& start_cov = DefaultResumeCovariance());
  /// 5 cm and 1 degree: a localisation's match against a map.
  static Eigen::Matrix3d DefaultResumeCovariance();
  /// The resumed session's keyframes (nodes 0 .. resumed_keyframes() - 1); 0 without Resume.
  std::size_t resumed_keyframes() const;
  /// Processes the next scan of the log.
  void AddScan(const LaserScan& scan);
  /// Runs the final optimisation. Call once after the last scan.
  void Finish();

  /// One pose per scan given, in the order given, stamped with the scan's timestamp.
  Trajectory trajectory() const;
  /// Keyframe nodes (stamped) and all edges.
  const PoseGraph& graph() const;
  const std::vector<LoopClosure>& loop_closures() const;
  const PipelineStats& stats() const;
  /// The check of the map against its own scans, made by Finish() (empty before, or with
  /// MapConsistencyOptions::enabled false). Keyframe indices are node indices.
  const MapConsistency& map_consistency() const;
  /// Keyframe scans' points in their robot frame, by node index (for maps of keyframes only).
  std::size_t keyframe_scan_index(std::size_t node_index) const;
  /// The beams of keyframe `node_index` (a resumed session's too): what the map draws of it.
  const RangeView& keyframe_view(std::size_t node_index) const;
  /// The keyframes (optimised poses, points, views) and the graph's edges as a Session; the
  /// caller adds the laser geometry and the configuration's text.
  Session MakeSession() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam2d
