// SPDX-License-Identifier: MIT
// The pipeline's state (private): tracking and keyframes in slam_pipeline.cpp, loop-closure
// search, verification and refinement in loop_closure.cpp.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "motion_model.h"
#include "slam2d/backend/incremental_optimizer.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/kd_tree.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d {

namespace pipeline {

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

struct Keyframe {
  NodeId id;
  std::size_t scan_index = 0;
  PointCloud2 points;          ///< robot frame, preprocessed
  /// Its scan's points that earlier keyframes saw through (DynamicFilterOptions), robot frame:
  /// in the local map, not in loop closure's matches.
  PointCloud2 moved_points;
  RangeView view;              ///< its scan's beams, for the dynamic filter
  double path_distance = 0.0;  ///< m travelled up to this keyframe
  /// Covariance of the chain edge into this keyframe (its frame; zero for the first).
  Eigen::Matrix3d edge_cov = Eigen::Matrix3d::Zero();
};

/// Where a scan sits: relative to the keyframe it was tracked after.
struct ScanPlacement {
  double timestamp = 0.0;
  std::size_t keyframe = 0;  ///< index into keyframes
  Pose2 T_kf_scan;
};

inline bool UsableMatch(const IcpResult& r) {
  return r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
}

}  // namespace pipeline

struct SlamPipeline::Impl {
  using Keyframe = pipeline::Keyframe;
  using ScanPlacement = pipeline::ScanPlacement;

  explicit Impl(PipelineConfig c) : config(std::move(c)), optimizer(OptimizerOptionsFor(config)) {}

  /// Re-optimisations on loop closure run without a kernel: a closure that passed the chi2
  /// gate against the graph's uncertainty may still have a large error in its own metric,
  /// and a kernel would switch exactly those (the most valuable) off before they act.
  static OptimizerOptions OptimizerOptionsFor(const PipelineConfig& c) { return c.optimizer; }

  PipelineConfig config;
  IncrementalOptimizer optimizer;
  bool debug = std::getenv("SLAM2D_DEBUG_LOOPS") != nullptr;
  bool debug_tracking = std::getenv("SLAM2D_DEBUG_TRACKING") != nullptr;
  std::vector<Keyframe> keyframes;
  std::vector<ScanPlacement> scans;
  std::vector<LoopClosure> closures;
  PipelineStats stats;

  // Tracking state.
  bool started = false;
  Pose2 last_odometry;
  Pose2 T_world_last;  ///< pose of the last scan
  double path_distance = 0.0;
  Pose2 T_world_last_scan_for_path;
  std::optional<KdTree2> local_map;                             ///< world frame
  std::optional<TargetNormals> local_map_normals;               ///< shared by its matches
  std::optional<LikelihoodGrid> local_map_grid;  ///< for tracking re-searches, built on demand
  Eigen::Matrix3d cov_last_keyframe = Eigen::Matrix3d::Zero();  ///< marginal, world frame
  std::size_t last_beams = 0;
  double last_timestamp = -INFINITY;
  Eigen::Matrix3d last_match_information = Eigen::Matrix3d::Zero();
  bool last_match_usable = false;

  Pose2 KeyframePose(std::size_t k) const { return optimizer.pose(keyframes[k].id); }

  /// The points of keyframes [first, last] in the frame `T_frame_world`, those within
  /// `radius` of that frame's origin, voxel-filtered; with_moved adds their moved points
  /// (the local map's, not loop closure's).
  PointCloud2 MergeKeyframes(std::size_t first, std::size_t last, const Pose2& T_frame_world,
                             double radius, bool with_moved = false) const;

  void RebuildLocalMap();

  /// What one tracking match did, counted into PipelineStats for the match that is kept.
  struct TrackingCounts {
    std::size_t researched = 0, recovered = 0, polished_again = 0;
  };
  /// Tracking's match of `points` against the local map from `guess`: MatchOrSearch, then a
  /// good match polished again (TrackingPolishOptions).
  IcpResult TrackScan(const PointCloud2& points, const Pose2& guess, double timestamp,
                      TrackingCounts& counts);
  /// ICP against the local map from `guess`, re-searched by the correlative matcher when
  /// poor (TrackingRecoveryOptions).
  IcpResult MatchOrSearch(const PointCloud2& points, const Pose2& guess, double timestamp,
                          CorrespondenceSearch& search, TrackingCounts& counts);

  /// A keyframe of `scan` (its `points` and, apart, its `moved_points`) at T_world, with the
  /// chain edge from the previous one.
  void AddKeyframe(std::size_t scan_index, const LaserScan& scan, PointCloud2 points,
                   PointCloud2 moved_points, const Pose2& T_world);
  /// The points of a scan placed at `T_world` that the local map's keyframes saw through
  /// (DynamicFilterOptions) left out; empty when there are none.
  /// `points` split into those the local map's keyframes saw through and the rest; nullopt
  /// when none were.
  std::optional<std::pair<PointCloud2, PointCloud2>> SplitMovedPoints(const PointCloud2& points,
                                                                      const Pose2& T_world);

  /// A loop-closure candidate's submap, in the candidate's frame.
  PointCloud2 Submap(std::size_t center) const;

  /// Verifies candidate keyframe `c` against the newest keyframe; adds the edge when accepted.
  /// Within a small uncertainty (the scaled position and heading sigmas of the newest
  /// keyframe's marginal) ICP from the estimate suffices; otherwise a correlative
  /// branch-and-bound search over the uncertainty window brings ICP into its basin. The chi2
  /// gate uses `gate_cov`, the newest keyframe's uncertainty relative to the candidate (world
  /// frame, before uncertainty_scale).
  bool TryLoopClosure(std::size_t c, double sigma_xy, double sigma_theta,
                      const Eigen::Matrix3d& gate_cov);

  /// The uncertainty each candidate in `chosen` is gated with: the newest keyframe's
  /// marginal, or where smaller (loop_closure.chain_gate) the covariance accumulated along
  /// the keyframe chain from the candidate.
  std::vector<Eigen::Matrix3d> GateCovariances(const std::vector<std::size_t>& chosen) const;

  void SearchLoopClosures();

  void Reoptimize();

  void Warn(const std::string& w);

  void AddScan(const LaserScan& scan);

  /// Dense refinement after the online pass: with loops closed the estimate is good enough
  /// for ICP from it alone, so every keyframe is matched against the earlier traversals that
  /// now lie within refine_radius, including those whose closure was missed online because
  /// the drift was too large at the time.
  std::size_t RefineClosures();

  void Finish();

  std::vector<std::size_t> pending_before_start;
};

}  // namespace slam2d
