// SPDX-License-Identifier: MIT
// Scan tracking: each scan placed against the local map from odometry's prediction, with the
// re-search of a poor match, the second polish of a good one and the dynamic filter.
#pragma once

#include <optional>

#include "local_map.h"
#include "slam2d/core/laser_scan.h"
#include "slam2d/pipeline/pipeline_observer.h"

namespace slam2d::pipeline {

/// How a scan was placed.
enum class TrackingOutcome {
  kMatched,           ///< by a usable match fused with odometry
  kPoorContradicted,  ///< a poor match odometry's noise cannot explain: by odometry
  kMatchFailed,       ///< ICP failed: by odometry
  kTooFewPoints,      ///< nothing to match: by odometry
};

/// A scan tracked: where it is and what of it goes into a keyframe.
struct TrackedScan {
  Pose2 T_world;
  TrackingOutcome outcome = TrackingOutcome::kTooFewPoints;
  PointCloud2 points;        ///< without its moved points
  PointCloud2 moved_points;  ///< seen through by the local map's keyframes (DynamicFilterOptions)
  /// The information of the match that placed it (kMatched only).
  std::optional<Eigen::Matrix3d> match_information;
  /// Its motion was predicted by odometry (else by constant velocity, MotionPriorOptions).
  bool by_odometry = true;
};

/// Counts of what tracking did, for PipelineStats.
struct TrackingCounts {
  std::size_t icp_failures = 0, researched = 0, recovered = 0, poor_placed_by_odometry = 0;
  std::size_t moved_points = 0, polished_again = 0, degenerate_matches = 0;
  std::size_t constant_velocity = 0;  ///< scans predicted by constant velocity
};

/// Owns the tracking frame: the pose of the last scan, the odometry or the last tracked motion
/// it was predicted from (MotionPriorOptions), and the path travelled.
class Tracker {
 public:
  explicit Tracker(const PipelineConfig& config);

  /// The first tracked scan: its pose is its odometry, or `T_world` (a resumed map's frame).
  void Start(const LaserScan& scan);
  void Start(const LaserScan& scan, const Pose2& T_world);
  /// Waits for a first scan with enough points: keeps odometry's reading.
  void SkipBeforeStart(const LaserScan& scan) { KeepOdometry(scan); }
  /// Places `scan` (its preprocessed `points`; `enough`: at least tracking_icp.min_points)
  /// against `map`, from the last pose moved by the predicted increment (odometry's, or the
  /// last tracked motion's). `time` is the scan's time since the log's first scan (for the
  /// observer).
  TrackedScan Track(const LaserScan& scan, PointCloud2 points, bool enough, LocalMap& map,
                    double time, PipelineObserver* observer);
  /// Moves the tracking frame with a keyframe that the back end moved from `before` to `after`.
  void Follow(const Pose2& before, const Pose2& after) {
    T_world_last_ = after * before.between(T_world_last_);
  }

  const Pose2& pose() const { return T_world_last_; }
  double path_distance() const { return path_distance_; }
  const TrackingCounts& counts() const { return counts_; }

 private:
  struct MatchCounts {
    std::size_t researched = 0, recovered = 0, polished_again = 0;
  };
  /// TrackPoints from `guess`; without odometry from the last pose too, the better kept.
  /// `search` serves `points` against the local map.
  IcpResult TrackFrom(const PointCloud2& points, const Pose2& guess, bool by_odometry,
                      LocalMap& map, CorrespondenceSearch& search, double time,
                      PipelineObserver* observer, MatchCounts& counts) const;
  /// MatchOrSearch, then a good match polished again (TrackingPolishOptions).
  IcpResult TrackPoints(const PointCloud2& points, const Pose2& guess, LocalMap& map,
                        CorrespondenceSearch& search, double time, PipelineObserver* observer,
                        MatchCounts& counts) const;
  /// ICP against the local map from `guess`, re-searched by the correlative matcher when
  /// poor (TrackingRecoveryOptions).
  IcpResult MatchOrSearch(const PointCloud2& points, const Pose2& guess, LocalMap& map,
                          CorrespondenceSearch& search, double time, PipelineObserver* observer,
                          MatchCounts& counts) const;
  /// `points` split into those the local map's keyframes saw through and the rest.
  struct MovedSplit {
    PointCloud2 kept, moved;
    std::vector<std::uint8_t> flags;  ///< per point of `points`: 1 = moved
  };
  /// nullopt when no point moved.
  std::optional<MovedSplit> SplitMovedPoints(const PointCloud2& points, const Pose2& T_world,
                                             const LocalMap& map) const;
  /// The pose of a scan from its match (or the prediction `guess`), counted; `noise` is the
  /// prediction's.
  Pose2 Place(const IcpResult& r, const Pose2& guess, const Pose2& delta,
              const OdometryNoise& noise, TrackedScan& out);
  /// The motion since the last scan: odometry's increment, or the last scan's tracked motion;
  /// sets `by_odometry`.
  Pose2 Predict(const LaserScan& scan, bool& by_odometry) const;
  void KeepOdometry(const LaserScan& scan);

  IcpOptions icp_;
  TrackingRecoveryOptions recovery_;
  TrackingPolishOptions polish_;
  DynamicFilterOptions dynamic_;
  OdometryNoise odometry_noise_;
  MotionPriorOptions motion_prior_;
  Pose2 last_odometry_;
  bool last_has_odometry_ = false;
  Pose2 last_motion_;  ///< the last scan's tracked motion (constant velocity)
  Pose2 T_world_last_;  ///< pose of the last scan
  double path_distance_ = 0.0;
  TrackingCounts counts_;
};

}  // namespace slam2d::pipeline
