// SPDX-License-Identifier: MIT

#include <cstdio>

#include "slam2d/core/error.h"
#include "slam_pipeline_impl.h"

namespace slam2d {

using pipeline::Clock;
using pipeline::Seconds;
using pipeline::UsableMatch;

PointCloud2 SlamPipeline::Impl::MergeKeyframes(std::size_t first, std::size_t last,
                                               const Pose2& T_frame_world, double radius,
                                               bool with_moved) const {
  const double radius_sq = radius * radius;
  PointCloud2 merged;
  auto add = [&](const PointCloud2& cloud, const Pose2& T) {
    for (const auto& p : cloud) {
      const Eigen::Vector2d q = T * p;
      if (q.squaredNorm() <= radius_sq) merged.push_back(q);
    }
  };
  for (std::size_t k = first; k <= last; ++k) {
    const Pose2 T = T_frame_world * KeyframePose(k);
    add(keyframes[k].points, T);
    if (with_moved) add(keyframes[k].moved_points, T);
  }
  if (config.local_map.voxel_size > 0.0 && !merged.empty()) {
    merged = VoxelDownsample(merged, config.local_map.voxel_size);
  }
  return merged;
}

void SlamPipeline::Impl::RebuildLocalMap() {
  const std::size_t n = keyframes.size();
  const std::size_t window = static_cast<std::size_t>(config.local_map.keyframes);
  const std::size_t first = n > window ? n - window : 0;
  local_map_normals.reset();  // refers to the tree replaced next
  local_map_grid.reset();
  local_map.emplace(
      MergeKeyframes(first, n - 1, Pose2(), std::numeric_limits<double>::infinity(), true));
  local_map_normals.emplace(*local_map, config.tracking_icp.normal_neighbors,
                            config.tracking_icp.normal_radius);
}

IcpResult SlamPipeline::Impl::TrackScan(const PointCloud2& points, const Pose2& guess,
                                        double timestamp, TrackingCounts& counts) {
  // The scan's nearest neighbours in the local map, searched again only where they can change.
  CorrespondenceSearch search(points, *local_map);
  const IcpResult r = MatchOrSearch(points, guess, timestamp, search, counts);
  const double w = config.tracking_polish.good_match_point_to_point_weight;
  if (w < 0.0 || r.status != IcpStatus::kConverged || r.rmse > config.tracking_recovery.max_rmse) {
    return r;
  }
  ++counts.polished_again;
  return PolishAgain(points, *local_map, r, w, config.tracking_icp, &*local_map_normals, &search);
}

IcpResult SlamPipeline::Impl::MatchOrSearch(const PointCloud2& points, const Pose2& guess,
                                            double timestamp, CorrespondenceSearch& search,
                                            TrackingCounts& counts) {
  IcpResult r =
      Align(points, *local_map, guess, config.tracking_icp, &*local_map_normals, &search);
  const TrackingRecoveryOptions& ro = config.tracking_recovery;
  const bool poor = !UsableMatch(r) || r.rmse > ro.max_rmse;
  if (debug_tracking) {
    const Eigen::Vector3d d = guess.between(r.T_target_source).vector();
    // ratio, std, axis: the match's translation information ratio, and its weakest direction's
    // sigma (m) and unit vector in the scan's frame (AnalyzeDegeneracy).
    const Degeneracy& g = r.degeneracy;
    std::fprintf(stderr,
                 "track t=%.2f usable=%d it=%d inl=%.2f rmse=%.3f d=[%.3f %.3f %.3f] ratio=%.1f "
                 "std=%.4f axis=[%.2f %.2f]\n",
                 timestamp - stats.first_timestamp, static_cast<int>(UsableMatch(r)), r.iterations,
                 r.inlier_ratio, r.rmse, d.x(), d.y(), d.z(), g.translation_ratio,
                 g.weakest_translation_std, g.weakest_translation.x(), g.weakest_translation.y());
  }
  if (!ro.enabled || !poor) return r;
  ++counts.researched;
  if (!local_map_grid) {
    // The local map near the newest keyframe (the scan is within a keyframe step of it).
    const Eigen::Vector2d c = KeyframePose(keyframes.size() - 1).translation();
    PointCloud2 near;
    for (const auto& p : local_map->points()) {
      if ((p - c).squaredNorm() <= ro.map_radius * ro.map_radius) near.push_back(p);
    }
    local_map_grid = BuildLikelihoodGrid(near, ro.grid);
  }
  CorrelativeOptions co;
  co.linear_window = ro.linear_window;
  co.angular_window = ro.angular_window;
  const CorrelativeResult cr = MatchCorrelative(points, *local_map_grid, guess, co);
  if (!cr.found) return r;
  const IcpResult alt = Align(points, *local_map, cr.T_target_source, config.tracking_icp,
                              &*local_map_normals, &search);
  if (debug_tracking) {
    const Eigen::Vector3d d = guess.between(alt.T_target_source).vector();
    std::fprintf(stderr, "  research score=%.2f usable=%d inl=%.2f rmse=%.3f d=[%.3f %.3f %.3f]\n",
                 cr.score, static_cast<int>(UsableMatch(alt)), alt.inlier_ratio, alt.rmse, d.x(),
                 d.y(), d.z());
  }
  // Only a good match replaces a poor one: a slightly better poor one is as likely the same
  // ambiguity (a corridor's axis) placed elsewhere.
  if (UsableMatch(alt) && alt.rmse <= ro.max_rmse &&
      (!UsableMatch(r) || alt.inlier_ratio >= r.inlier_ratio)) {
    ++counts.recovered;
    return alt;
  }
  return r;
}

std::optional<std::pair<PointCloud2, PointCloud2>> SlamPipeline::Impl::SplitMovedPoints(
    const PointCloud2& points, const Pose2& T_world) {
  const std::size_t n = keyframes.size();
  const std::size_t window = static_cast<std::size_t>(config.local_map.keyframes);
  std::vector<PlacedView> views;
  for (std::size_t k = n > window ? n - window : 0; k < n; ++k) {
    views.push_back({KeyframePose(k), &keyframes[k].view});
  }
  const std::vector<std::uint8_t> moved =
      MovedPoints(points, T_world, views, config.dynamic_filter.points);
  if (std::find(moved.begin(), moved.end(), 1) == moved.end()) return std::nullopt;
  std::pair<PointCloud2, PointCloud2> split;  // kept, moved
  split.first.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (moved[i] ? split.second : split.first).push_back(points[i]);
    if (moved[i] && debug_tracking) {
      std::fprintf(stderr, "moved t=%.3f p=%.3f %.3f\n", last_timestamp, points[i].x(),
                   points[i].y());
    }
  }
  return split;
}

void SlamPipeline::Impl::AddKeyframe(std::size_t scan_index, const LaserScan& scan,
                                     PointCloud2 points, PointCloud2 moved_points,
                                     const Pose2& T_world) {
  const double timestamp = scan.timestamp;
  Keyframe kf;
  kf.moved_points = std::move(moved_points);
  kf.view = MakeRangeView(scan, std::numeric_limits<double>::infinity());
  kf.id = NodeId(static_cast<std::int64_t>(keyframes.size()));
  kf.scan_index = scan_index;
  kf.points = std::move(points);
  kf.path_distance = path_distance;
  optimizer.AddNode(kf.id, T_world, timestamp);
  if (keyframes.empty()) {
    optimizer.SetFixed(kf.id);
  } else {
    const Keyframe& prev = keyframes.back();
    const Pose2 T_prev = optimizer.pose(prev.id);
    Edge e;
    e.from = prev.id;
    e.to = kf.id;
    e.measurement = T_prev.between(T_world);
    const Eigen::Matrix3d odo_info =
        pipeline::SafeInverse(pipeline::OdometryCovariance(e.measurement, config.odometry_noise));
    Eigen::Matrix3d match_cov =
        last_match_usable ? pipeline::MatchCovariance(last_match_information, config.match_noise)
                          : Eigen::Matrix3d::Identity() * 1e4;
    e.information = pipeline::SafeInverse(match_cov) + odo_info;
    e.information = 0.5 * (e.information + e.information.transpose());
    e.kind = last_match_usable ? EdgeKind::kScanMatch : EdgeKind::kOdometry;
    optimizer.AddEdge(e);
    kf.edge_cov = pipeline::SafeInverse(e.information);
    cov_last_keyframe =
        pipeline::PropagateCovariance(cov_last_keyframe, T_prev, e.measurement, kf.edge_cov);
  }
  keyframes.push_back(std::move(kf));
  ++stats.keyframes;
}

void SlamPipeline::Impl::Warn(const std::string& w) {
  if (std::find(stats.warnings.begin(), stats.warnings.end(), w) == stats.warnings.end()) {
    stats.warnings.push_back(w);
  }
}

void SlamPipeline::Impl::AddScan(const LaserScan& scan) {
  const std::size_t index = scans.size();
  ++stats.scans;
  if (index == 0) stats.first_timestamp = scan.timestamp;
  stats.last_timestamp = scan.timestamp;
  if (scan.timestamp < last_timestamp) {
    ++stats.timestamps_backwards;
    Warn("scan timestamps step backwards; scans processed in file order");
  }
  if (index > 0 && scan.timestamp > last_timestamp) {
    const double gap = scan.timestamp - last_timestamp;
    stats.longest_time_gap = std::max(stats.longest_time_gap, gap);
    // Reported, not acted on: tracking across a gap is as across any step, from odometry's
    // motion refined by one scan match against the local map.
    if (gap > config.input.max_time_gap && ++stats.time_gaps == 1) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "time gaps between scans longer than %g s (the first: %.1f s before the "
                    "scan at t=%.3f): the motion across a gap rests on odometry and one scan match",
                    config.input.max_time_gap, gap, scan.timestamp);
      Warn(buf);
    }
  }
  last_timestamp = scan.timestamp;
  if (last_beams != 0 && scan.ranges.size() != last_beams) {
    ++stats.beam_count_changes;
    Warn("beam count varies between scans");
  }
  last_beams = scan.ranges.size();

  auto t0 = Clock::now();
  PointCloud2 points = Preprocess(scan, config.preprocess);
  stats.preprocess_s += Seconds(t0);
  const bool enough = points.size() >= config.tracking_icp.min_points;
  if (!enough) {
    ++stats.empty_scans;
    Warn("some scans have too few valid points (placed by odometry)");
  } else {
    const auto returns = std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                       [&](float r) { return IsValidReading(scan, r); });
    if (static_cast<double>(returns) <
        config.input.min_return_fraction * static_cast<double>(scan.ranges.size())) {
      ++stats.sparse_scans;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "some scans have returns on fewer than %g%% of their beams (tracked on few "
                    "points)",
                    100.0 * config.input.min_return_fraction);
      Warn(buf);
    }
  }

  if (!started) {
    if (!enough) {  // wait for a usable first scan; place this one at its odometry
      scans.push_back({scan.timestamp, 0, Pose2()});
      pending_before_start.push_back(index);
      last_odometry = scan.odometry;
      return;
    }
    started = true;
    last_odometry = scan.odometry;
    T_world_last = scan.odometry;
    last_match_usable = false;
    AddKeyframe(index, scan, std::move(points), {}, T_world_last);
    RebuildLocalMap();
    for (std::size_t i : pending_before_start) scans[i].keyframe = 0;
    scans.push_back({scan.timestamp, 0, Pose2()});
    return;
  }

  t0 = Clock::now();
  const Pose2 delta = last_odometry.between(scan.odometry);
  last_odometry = scan.odometry;
  const Pose2 guess = T_world_last * delta;
  Pose2 T_world = guess;
  last_match_usable = false;
  PointCloud2 moved_points;
  if (enough) {
    TrackingCounts counts;
    IcpResult r = TrackScan(points, guess, scan.timestamp, counts);
    // Moved points are told where a good match placed the scan: odometry's guess is too rough
    // for it on a turn, and a poor match can be as wrong.
    if (config.dynamic_filter.enabled && UsableMatch(r) &&
        r.rmse <= config.tracking_recovery.max_rmse) {
      auto split = SplitMovedPoints(points, r.T_target_source);
      if (split && split->first.size() >= config.tracking_icp.min_points) {
        stats.moved_points += split->second.size();
        points = std::move(split->first);
        moved_points = std::move(split->second);
        counts = {};
        r = TrackScan(points, guess, scan.timestamp, counts);
      }
    }
    stats.tracking_researched += counts.researched;
    stats.tracking_recovered += counts.recovered;
    stats.tracking_polished_again += counts.polished_again;
    const bool usable = UsableMatch(r);
    Eigen::Matrix3d odo_info = Eigen::Matrix3d::Zero();
    if (usable) {
      odo_info = pipeline::SafeInverse(pipeline::OdometryCovariance(delta, config.odometry_noise));
    }
    // A poor match that odometry's noise cannot explain (TrackingRecoveryOptions).
    const TrackingRecoveryOptions& ro = config.tracking_recovery;
    const bool contradicted =
        usable && ro.odometry_when_poor && r.rmse > ro.max_rmse &&
        pipeline::OdometryChi2(guess, r.T_target_source, odo_info) > ro.odometry_gate;
    if (contradicted) {
      ++stats.tracking_poor_placed_by_odometry;
      Warn("some tracking matches stayed poor and contradicted odometry (placed by odometry)");
    } else if (usable) {
      Pose2 icp_pose = r.T_target_source;
      if (r.degeneracy.degenerate) {
        // Along a corridor's axis ICP slides freely: keep odometry's motion in that direction.
        icp_pose =
            pipeline::RemoveDegenerateMotion(guess, icp_pose, r.degeneracy.weakest_translation);
      }
      T_world = pipeline::FuseWithOdometry(icp_pose, r.information, guess, odo_info);
      last_match_information = r.information;
      last_match_usable = true;
      if (r.degeneracy.degenerate) ++stats.degenerate_matches;
    } else {
      ++stats.tracking_icp_failures;
      Warn("tracking ICP failed on some scans (placed by odometry)");
    }
  } else {
    ++stats.tracking_icp_failures;
  }
  stats.tracking_s += Seconds(t0);
  path_distance += T_world_last.between(T_world).translation().norm();
  T_world_last = T_world;

  const Pose2 since_kf = KeyframePose(keyframes.size() - 1).between(T_world);
  if (enough && (since_kf.translation().norm() >= config.keyframes.min_translation ||
                 std::abs(since_kf.theta()) >= config.keyframes.min_rotation)) {
    AddKeyframe(index, scan, std::move(points), std::move(moved_points), T_world);
    RebuildLocalMap();
    SearchLoopClosures();
  }
  const std::size_t kf = keyframes.size() - 1;
  scans.push_back({scan.timestamp, kf, KeyframePose(kf).between(T_world_last)});
}

void SlamPipeline::Impl::Finish() {
  if (!started) throw Error("no scan with enough valid points: nothing to map");
  const auto t0 = Clock::now();
  // The final optimisation starts from the closed-loop estimate, where a false closure is
  // the one edge left with a large error: the kernel turns it down.
  OptimizerOptions o = OptimizerOptionsFor(config);
  o.SetKernel(EdgeKind::kLoopClosure, config.loop_closure.kernel);
  o.solver = Solver::kLevenbergMarquardt;
  o.max_iterations = config.final_iterations;
  o.relative_chi2_tolerance = 1e-9;
  o.step_tolerance = 1e-9;
  optimizer.Optimize(o);
  if (config.loop_closure.enabled && config.loop_closure.refine_radius > 0.0) {
    stats.refined_closures = RefineClosures();
    if (stats.refined_closures > 0) optimizer.Optimize(o);
  }
  stats.final_optimize_s = Seconds(t0);
}

SlamPipeline::SlamPipeline(PipelineConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {}
SlamPipeline::~SlamPipeline() = default;
void SlamPipeline::AddScan(const LaserScan& scan) { impl_->AddScan(scan); }
void SlamPipeline::Finish() { impl_->Finish(); }

Trajectory SlamPipeline::trajectory() const {
  Trajectory t;
  t.reserve(impl_->scans.size());
  for (const pipeline::ScanPlacement& s : impl_->scans) {
    t.push_back({s.timestamp, impl_->KeyframePose(s.keyframe) * s.T_kf_scan});
  }
  return t;
}

const PoseGraph& SlamPipeline::graph() const { return impl_->optimizer.graph(); }
const std::vector<LoopClosure>& SlamPipeline::loop_closures() const { return impl_->closures; }
const PipelineStats& SlamPipeline::stats() const { return impl_->stats; }
std::size_t SlamPipeline::keyframe_scan_index(std::size_t node_index) const {
  return impl_->keyframes.at(node_index).scan_index;
}

}  // namespace slam2d
