// SPDX-License-Identifier: MIT
// The keyframes and the back end: a pose-graph node per keyframe, the chain of scan-match
// edges between consecutive keyframes, the loop-closure edges, and their optimisation.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "slam2d/backend/incremental_optimizer.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/point_cloud.h"
#include "slam2d/pipeline/pipeline_config.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "search_region.h"

namespace slam2d::pipeline {

struct Keyframe {
  NodeId id;
  std::size_t scan_index = 0;
  double timestamp = 0.0;  ///< its scan's
  PointCloud2 points;      ///< robot frame, preprocessed
  /// Its scan's points that earlier keyframes saw through (DynamicFilterOptions), robot frame:
  /// in the local map, not in loop closure's matches.
  PointCloud2 moved_points;
  RangeView view;              ///< its scan's beams, for the dynamic filter
  double path_distance = 0.0;  ///< m travelled up to this keyframe
  /// Covariance of the chain edge into this keyframe (its frame; zero for the first).
  Eigen::Matrix3d edge_cov = Eigen::Matrix3d::Zero();
  /// What that edge adds to the loop search's region: edge_cov plus the drift model's
  /// (DriftCovariance); huge where no chain edge leads in (a run's first keyframe).
  Eigen::Matrix3d search_edge_cov = kNoChainEdge;
  static inline const Eigen::Matrix3d kNoChainEdge = Eigen::Matrix3d::Identity() * 1e12;
};

/// What a new keyframe is made of (KeyframeGraph::Add).
struct KeyframeInput {
  std::size_t scan_index = 0;
  double timestamp = 0.0;
  Pose2 T_world;  ///< where tracking placed it
  PointCloud2 points, moved_points;
  RangeView view;
  double path_distance = 0.0;
  /// The information of the scan match that placed it (IcpResult::information); none when
  /// it was placed by odometry alone.
  std::optional<Eigen::Matrix3d> match_information;
  /// The motion since the previous keyframe was predicted by odometry throughout (else,
  /// somewhere, by constant velocity: the chain edge takes that prediction's noise).
  bool by_odometry = true;
};

/// Keyframes in the order made, each a node of the back end's graph (node id = index).
/// Keyframes are stored in a deque: references to them stay valid as keyframes are added.
class KeyframeGraph {
 public:
  explicit KeyframeGraph(const PipelineConfig& config);

  /// Adds a keyframe with the chain edge from the previous one: the scan match's information
  /// (MatchCovariance, with its noise floor) plus odometry's over the same motion, or odometry's
  /// alone (a kOdometry edge) without a match. The first keyframe is held fixed.
  void Add(KeyframeInput input);
  /// Continues a saved session (before any keyframe of this run): its keyframes, edges and
  /// fixed nodes become the graph's first ones. The run's first keyframe is then tied to the
  /// session's nearest keyframe by an edge of the localisation's covariance `start_cov` (its
  /// frame) instead of a chain edge, and its path distance continues the session's, at least
  /// min_path_distance on, so that loop closure may close to any of the session's keyframes.
  void Resume(Session session, const Eigen::Matrix3d& start_cov);
  /// The first keyframe of this run: 0, or the resumed session's keyframe count.
  std::size_t first_of_run() const { return first_of_run_; }
  /// Adds an accepted loop closure's edge (kind kLoopClosure) and records it.
  void AddLoopClosure(const Edge& edge, const LoopClosure& closure);

  /// Re-optimises with the pipeline's optimiser options and updates the newest keyframe's
  /// marginal covariance.
  void Reoptimize();
  /// Optimises with other options (the final optimisation); the marginal is not updated.
  void Optimize(const OptimizerOptions& options);

  std::size_t size() const { return keyframes_.size(); }
  bool empty() const { return keyframes_.empty(); }
  const Keyframe& operator[](std::size_t k) const { return keyframes_[k]; }
  std::size_t newest() const { return keyframes_.size() - 1; }
  Pose2 pose(std::size_t k) const { return optimizer_.pose(keyframes_[k].id); }
  /// The keyframes' positions, pose(k).translation(), kept until they may have moved.
  const std::vector<Eigen::Vector2d>& positions() const;
  /// Changes whenever keyframes already made may have moved (an optimisation, a resume):
  /// what was computed from their poses under another version is out of date.
  std::uint64_t pose_version() const { return pose_version_; }
  /// The newest keyframe's world-frame covariance: propagated along the chain since the last
  /// re-optimisation, from the back end's marginal there.
  const Eigen::Matrix3d& newest_covariance() const { return newest_cov_; }
  /// The region the loop-closure search covers around the newest keyframe (world frame): the
  /// back end's marginal at the last re-optimisation times uncertainty_scale, propagated
  /// since along the chain with each edge's covariance plus the drift model's
  /// (LoopClosureOptions::drift_*). Calibrated: its 3-sigma region holds the true pose.
  const Eigen::Matrix3d& search_covariance() const { return search_cov_; }
  const PoseGraph& graph() const { return optimizer_.graph(); }
  const std::vector<LoopClosure>& closures() const { return closures_; }
  /// This run's edges besides the chain (its loop closures, a resumed run's tie), in the
  /// order added: what the loop search's regions may be bounded along (PathRegions).
  const std::vector<GraphLink>& links() const { return links_; }
  /// The keyframes' poses and search_edge_cov, for PathRegions.
  ChainView chain_view() const;

  /// The points of keyframes [first, last] in the frame `T_frame_world`, those within
  /// `radius` of that frame's origin, voxel-filtered (`voxel_size` > 0); with_moved adds their
  /// moved points (the local map's, not loop closure's).
  PointCloud2 Merge(std::size_t first, std::size_t last, const Pose2& T_frame_world, double radius,
                    double voxel_size, bool with_moved = false) const;

 private:
  /// The resumed run's first keyframe `kf` (at T_world): the edge from the session's nearest
  /// keyframe, and the search region from the localisation's covariance.
  void TieToSession(const Keyframe& kf, const Pose2& T_world);

  OdometryNoise odometry_noise_;
  OdometryNoise constant_velocity_noise_;
  MatchNoiseFloor match_noise_;
  LoopClosureOptions loop_;
  IncrementalOptimizer optimizer_;
  std::deque<Keyframe> keyframes_;
  Eigen::Matrix3d newest_cov_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d search_cov_ = Eigen::Matrix3d::Zero();
  std::vector<LoopClosure> closures_;
  std::vector<GraphLink> links_;
  std::uint64_t pose_version_ = 0;
  mutable std::vector<Eigen::Vector2d> positions_;  ///< positions(), of positions_version_
  mutable std::uint64_t positions_version_ = 0;
  std::size_t first_of_run_ = 0;
  double path_offset_ = 0.0;  ///< m, added to this run's path distances
  Eigen::Matrix3d start_cov_ = Eigen::Matrix3d::Zero();
};

}  // namespace slam2d::pipeline
