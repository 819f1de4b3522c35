// SPDX-License-Identifier: MIT
// What the pipeline decides, scan by scan, for a caller that wants to watch (`slam2d run
// --verbose`, a visualiser, a test). The pipeline never prints.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// One tracking match of a scan against the local map, before it is fused with odometry.
struct TrackingMatchEvent {
  double time = 0.0;  ///< s since the log's first scan
  bool usable = false;
  int iterations = 0;
  double inlier_ratio = 0.0;
  double rmse = 0.0;  ///< m
  /// The match's correction of odometry's guess, guess^-1 * match: [x, y] m, theta rad.
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  double translation_ratio = 0.0;        ///< the match's translation information ratio
  double weakest_translation_std = 0.0;  ///< m, its weakest direction's sigma
  Eigen::Vector2d weakest_translation = Eigen::Vector2d::Zero();  ///< unit, scan frame
};

/// A poor tracking match searched again by the correlative matcher, and ICP from its best.
struct TrackingResearchEvent {
  double score = 0.0;  ///< the correlative search's best score
  bool usable = false;
  double inlier_ratio = 0.0;
  double rmse = 0.0;
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();  ///< as TrackingMatchEvent's
};

/// How a loop-closure candidate was decided.
enum class LoopVerdict {
  kAccepted,
  kRejectedCorrelative,    ///< the correlative search found no placement
  kRejectedIcp,            ///< ICP did not converge, or too few inliers, or too high an RMSE
  kRejectedDegenerate,     ///< degenerate or ambiguous, and partial closures are off
  kRejectedAlias,          ///< ambiguous, correcting by half its alias period or more
  kRejectedOutsideWindow,  ///< ICP carried the match out of the search window
  kRejectedContext,        ///< a wide search the recent keyframes' context does not confirm
  kRejectedFreeSpace,      ///< one keyframe's neighbours saw through the other's points
  kRejectedGate,           ///< inconsistent with the graph (chi2 gate)
};

/// A loop-closure candidate between the newest keyframe and an earlier one.
struct LoopCandidateEvent {
  LoopVerdict verdict = LoopVerdict::kAccepted;
  double time = 0.0;                       ///< s since the log's first scan, of the newest keyframe
  double candidate_time = 0.0;             ///< s since the log's first scan, of the candidate
  std::size_t current = 0, candidate = 0;  ///< keyframe indices
  double sigma_xy = 0.0, sigma_theta = 0.0;  ///< m, rad: the scaled uncertainty searched
  bool searched = false;  ///< a correlative search ran (else ICP from the estimate)
  double score = 0.0;     ///< the correlative search's best score (1 without a search)
  /// The match's correction of the estimate, guess^-1 * match, in the current keyframe's
  /// frame ([x, y] m, theta rad, wrapped); zero where the correlative search found nothing.
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  double inlier_ratio = 0.0;
  double rmse = 0.0;
  double chi2 = 0.0;           ///< against the graph (only once the match passed its checks)
  double linear_window = 0.0;  ///< m, half width of the correlative window (0 without a search)
  double ambiguity = 0.0;      ///< m, distance between the best and second placement (0: none)
  /// FreeSpaceConflict of the match (once it passed ICP's checks): the fraction of points
  /// that the other keyframe's neighbours saw through.
  double free_space_conflict = 0.0;
  bool degenerate = false;
};

/// Receives the pipeline's decisions as they are made. Every method does nothing by default;
/// override those you need. Called on the thread that calls SlamPipeline::AddScan.
class PipelineObserver {
 public:
  virtual ~PipelineObserver() = default;
  virtual void OnTrackingMatch(const TrackingMatchEvent& /*event*/) {}
  virtual void OnTrackingResearch(const TrackingResearchEvent& /*event*/) {}
  /// Points of the scan stamped `timestamp` (robot frame) that the local map's keyframes saw
  /// through (DynamicFilterOptions), left out of its tracking.
  virtual void OnMovedPoints(double /*timestamp*/, const PointCloud2& /*points*/) {}
  virtual void OnLoopCandidate(const LoopCandidateEvent& /*event*/) {}
};

}  // namespace slam2d
