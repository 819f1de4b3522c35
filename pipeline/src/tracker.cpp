// SPDX-License-Identifier: MIT
#include "tracker.h"

#include <algorithm>

#include "motion_model.h"

namespace slam2d::pipeline {
namespace {

// Matched from standing still, a scan without odometry replaces the constant-velocity match
// when it has more inliers by this margin (Tracker::TrackFrom).
constexpr double kHypothesisInlierMargin = 0.02;

bool UsableMatch(const IcpResult& r) {
  return r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
}

TrackingMatchEvent MatchEvent(const IcpResult& r, const Pose2& guess, double time) {
  const Degeneracy& g = r.degeneracy;
  return {time,
          UsableMatch(r),
          r.iterations,
          r.inlier_ratio,
          r.rmse,
          guess.between(r.T_target_source).vector(),
          g.translation_ratio,
          g.weakest_translation_std,
          g.weakest_translation};
}

}  // namespace

Tracker::Tracker(const PipelineConfig& config)
    : icp_(config.tracking_icp),
      recovery_(config.tracking_recovery),
      polish_(config.tracking_polish),
      dynamic_(config.dynamic_filter),
      odometry_noise_(config.odometry_noise),
      motion_prior_(config.motion_prior) {}

void Tracker::Start(const LaserScan& scan) { Start(scan, scan.odometry); }

void Tracker::Start(const LaserScan& scan, const Pose2& T_world) {
  KeepOdometry(scan);
  T_world_last_ = T_world;
}

void Tracker::KeepOdometry(const LaserScan& scan) {
  last_odometry_ = scan.odometry;
  last_has_odometry_ = scan.has_odometry;
}

Pose2 Tracker::Predict(const LaserScan& scan, bool& by_odometry) const {
  const MotionPrior source = motion_prior_.source;
  by_odometry = source == MotionPrior::kOdometry ||
                (source == MotionPrior::kAuto && scan.has_odometry && last_has_odometry_);
  if (by_odometry) return last_odometry_.between(scan.odometry);
  // Constant velocity per scan: the last scan's tracked motion again. Not scaled by the time
  // steps: logs' stamps jitter (Intel's steps run from 1 ms to 1.3 s at a steady scan rate).
  return last_motion_;
}

IcpResult Tracker::TrackFrom(const PointCloud2& points, const Pose2& guess, bool by_odometry,
                             LocalMap& map, CorrespondenceSearch& search, double time,
                             PipelineObserver* observer, MatchCounts& counts) const {
  IcpResult r = TrackPoints(points, guess, map, search, time, observer, counts);
  if (by_odometry) return r;
  // Without odometry a start or a stop (the robot's speed changing faster than it did) is
  // not foreseen: the scan is matched from standing still too, and the better match kept.
  MatchCounts still_counts;
  const IcpResult still =
      TrackPoints(points, T_world_last_, map, search, time, nullptr, still_counts);
  // RMSEs of matches that stopped at different gates do not compare: a good match replaces
  // a poor one, and a converged one a match with fewer inliers by the margin.
  const bool r_good = UsableMatch(r) && r.rmse <= recovery_.max_rmse;
  const bool still_good = UsableMatch(still) && still.rmse <= recovery_.max_rmse;
  const bool better = still_good && (!r_good || (still.status == IcpStatus::kConverged &&
                                                 still.inlier_ratio > r.inlier_ratio +
                                                                          kHypothesisInlierMargin));
  if (!better) return r;
  counts = still_counts;
  return still;
}

TrackedScan Tracker::Track(const LaserScan& scan, PointCloud2 points, bool enough, LocalMap& map,
                           double time, PipelineObserver* observer) {
  bool by_odometry = true;
  const Pose2 delta = Predict(scan, by_odometry);
  KeepOdometry(scan);
  const Pose2 guess = T_world_last_ * delta;
  const OdometryNoise& noise = by_odometry ? odometry_noise_ : motion_prior_.constant_velocity_noise;
  if (!by_odometry) ++counts_.constant_velocity;
  TrackedScan out;
  out.by_odometry = by_odometry;
  out.T_world = guess;
  if (enough) {
    MatchCounts counts;
    // The scan's nearest neighbours in the local map, searched again only where they can
    // change: shared by every match of this scan.
    CorrespondenceSearch search(points, map.tree());
    IcpResult r = TrackFrom(points, guess, by_odometry, map, search, time, observer, counts);
    // Moved points are told where a good match placed the scan: odometry's guess is too rough
    // for it on a turn, and a poor match can be as wrong.
    if (dynamic_.enabled && UsableMatch(r) && r.rmse <= recovery_.max_rmse) {
      auto split = SplitMovedPoints(points, r.T_target_source, map);
      if (split && observer != nullptr) observer->OnMovedPoints(scan.timestamp, split->moved);
      if (split && split->kept.size() >= icp_.min_points) {
        counts_.moved_points += split->moved.size();
        points = std::move(split->kept);
        search.KeepOnly(points, split->flags);
        out.moved_points = std::move(split->moved);
        counts = {};
        r = TrackFrom(points, guess, by_odometry, map, search, time, observer, counts);
      }
    }
    counts_.researched += counts.researched;
    counts_.recovered += counts.recovered;
    counts_.polished_again += counts.polished_again;
    out.T_world = Place(r, guess, delta, noise, out);
  } else {
    ++counts_.icp_failures;
  }
  out.points = std::move(points);
  last_motion_ = T_world_last_.between(out.T_world);
  path_distance_ += last_motion_.translation().norm();
  T_world_last_ = out.T_world;
  return out;
}

Pose2 Tracker::Place(const IcpResult& r, const Pose2& guess, const Pose2& delta,
                     const OdometryNoise& noise, TrackedScan& out) {
  const bool usable = UsableMatch(r);
  Eigen::Matrix3d odo_info = Eigen::Matrix3d::Zero();
  if (usable) odo_info = SafeInverse(OdometryCovariance(delta, noise));
  // A poor match that odometry's noise cannot explain (TrackingRecoveryOptions).
  const bool contradicted =
      usable && recovery_.odometry_when_poor && r.rmse > recovery_.max_rmse &&
      OdometryChi2(guess, r.T_target_source, odo_info) > recovery_.odometry_gate;
  if (contradicted) {
    ++counts_.poor_placed_by_odometry;
    out.outcome = TrackingOutcome::kPoorContradicted;
    return guess;
  }
  if (!usable) {
    ++counts_.icp_failures;
    out.outcome = TrackingOutcome::kMatchFailed;
    return guess;
  }
  Pose2 icp_pose = r.T_target_source;
  if (r.degeneracy.degenerate) {
    // Along a corridor's axis ICP slides freely: keep odometry's motion in that direction.
    icp_pose = RemoveDegenerateMotion(guess, icp_pose, r.degeneracy.weakest_translation);
    ++counts_.degenerate_matches;
  }
  out.outcome = TrackingOutcome::kMatched;
  out.match_information = r.information;
  return FuseWithOdometry(icp_pose, r.information, guess, odo_info);
}

IcpResult Tracker::TrackPoints(const PointCloud2& points, const Pose2& guess, LocalMap& map,
                               CorrespondenceSearch& search, double time,
                               PipelineObserver* observer, MatchCounts& counts) const {
  const IcpResult r = MatchOrSearch(points, guess, map, search, time, observer, counts);
  const double w = polish_.good_match_point_to_point_weight;
  if (w < 0.0 || r.status != IcpStatus::kConverged || r.rmse > recovery_.max_rmse) return r;
  ++counts.polished_again;
  return PolishAgain(points, map.tree(), r, w, icp_, &map.normals(), &search);
}

IcpResult Tracker::MatchOrSearch(const PointCloud2& points, const Pose2& guess, LocalMap& map,
                                 CorrespondenceSearch& search, double time,
                                 PipelineObserver* observer, MatchCounts& counts) const {
  const IcpResult r = Align(points, map.tree(), guess, icp_, &map.normals(), &search);
  if (observer != nullptr) observer->OnTrackingMatch(MatchEvent(r, guess, time));
  const bool poor = !UsableMatch(r) || r.rmse > recovery_.max_rmse;
  if (!recovery_.enabled || !poor) return r;
  ++counts.researched;
  CorrelativeOptions co;
  co.linear_window = recovery_.linear_window;
  co.angular_window = recovery_.angular_window;
  const CorrelativeResult cr = MatchCorrelative(points, map.Grid(), guess, co);
  if (!cr.found) return r;
  const IcpResult alt =
      Align(points, map.tree(), cr.T_target_source, icp_, &map.normals(), &search);
  if (observer != nullptr) {
    observer->OnTrackingResearch({cr.score, UsableMatch(alt), alt.inlier_ratio, alt.rmse,
                                  guess.between(alt.T_target_source).vector()});
  }
  // Only a good match replaces a poor one: a slightly better poor one is as likely the same
  // ambiguity (a corridor's axis) placed elsewhere.
  if (UsableMatch(alt) && alt.rmse <= recovery_.max_rmse &&
      (!UsableMatch(r) || alt.inlier_ratio >= r.inlier_ratio)) {
    ++counts.recovered;
    return alt;
  }
  return r;
}

std::optional<Tracker::MovedSplit> Tracker::SplitMovedPoints(const PointCloud2& points,
                                                             const Pose2& T_world,
                                                             const LocalMap& map) const {
  MovedSplit split;
  split.flags = MovedPoints(points, T_world, map.views(), dynamic_.points);
  if (std::find(split.flags.begin(), split.flags.end(), 1) == split.flags.end()) {
    return std::nullopt;
  }
  split.kept.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (split.flags[i] ? split.moved : split.kept).push_back(points[i]);
  }
  return split;
}

}  // namespace slam2d::pipeline
