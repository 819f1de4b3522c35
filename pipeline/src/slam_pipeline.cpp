// SPDX-License-Identifier: MIT
#include "slam2d/pipeline/slam_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <Eigen/Eigenvalues>
#include <limits>
#include <optional>
#include <unordered_set>

#include "motion_model.h"
#include "slam2d/backend/incremental_optimizer.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d {

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

struct Keyframe {
  NodeId id;
  std::size_t scan_index = 0;
  PointCloud2 points;          ///< robot frame, preprocessed
  double path_distance = 0.0;  ///< m travelled up to this keyframe
};

/// Where a scan sits: relative to the keyframe it was tracked after.
struct ScanPlacement {
  double timestamp = 0.0;
  std::size_t keyframe = 0;  ///< index into keyframes
  Pose2 T_kf_scan;
};

bool UsableMatch(const IcpResult& r) {
  return r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
}

}  // namespace


struct SlamPipeline::Impl {
  explicit Impl(PipelineConfig c) : config(std::move(c)), optimizer(OptimizerOptionsFor(config)) {}

  /// Re-optimisations on loop closure run without a kernel: a closure that passed the chi2
  /// gate against the graph's uncertainty may still have a large error in its own metric,
  /// and a kernel would switch exactly those (the most valuable) off before they act.
  static OptimizerOptions OptimizerOptionsFor(const PipelineConfig& c) { return c.optimizer; }

  PipelineConfig config;
  IncrementalOptimizer optimizer;
  bool debug = std::getenv("SLAM2D_DEBUG_LOOPS") != nullptr;
  std::vector<Keyframe> keyframes;
  std::vector<ScanPlacement> scans;
  std::vector<LoopClosure> closures;
  PipelineStats stats;

  // Tracking state.
  bool started = false;
  Pose2 last_odometry;
  Pose2 T_world_last;           ///< pose of the last scan
  double path_distance = 0.0;
  Pose2 T_world_last_scan_for_path;
  std::optional<KdTree2> local_map;  ///< world frame
  Eigen::Matrix3d cov_last_keyframe = Eigen::Matrix3d::Zero();  ///< marginal, world frame
  std::size_t last_beams = 0;
  double last_timestamp = -INFINITY;
  Eigen::Matrix3d last_match_information = Eigen::Matrix3d::Zero();
  bool last_match_usable = false;

  Pose2 KeyframePose(std::size_t k) const { return optimizer.pose(keyframes[k].id); }

  /// The points of keyframes [first, last] in the frame `T_frame_world`, those within
  /// `radius` of that frame's origin, voxel-filtered.
  PointCloud2 MergeKeyframes(std::size_t first, std::size_t last, const Pose2& T_frame_world,
                             double radius) const {
    const double radius_sq = radius * radius;
    PointCloud2 merged;
    for (std::size_t k = first; k <= last; ++k) {
      const Pose2 T = T_frame_world * KeyframePose(k);
      for (const auto& p : keyframes[k].points) {
        const Eigen::Vector2d q = T * p;
        if (q.squaredNorm() <= radius_sq) merged.push_back(q);
      }
    }
    if (config.local_map.voxel_size > 0.0 && !merged.empty()) {
      merged = VoxelDownsample(merged, config.local_map.voxel_size);
    }
    return merged;
  }

  void RebuildLocalMap() {
    const std::size_t n = keyframes.size();
    const std::size_t window = static_cast<std::size_t>(config.local_map.keyframes);
    const std::size_t first = n > window ? n - window : 0;
    local_map.emplace(MergeKeyframes(first, n - 1, Pose2(), std::numeric_limits<double>::infinity()));
  }

  void AddKeyframe(std::size_t scan_index, double timestamp, PointCloud2 points, const Pose2& T_world) {
    Keyframe kf;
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
      Eigen::Matrix3d match_cov = last_match_usable
                                      ? pipeline::MatchCovariance(last_match_information, config.match_noise)
                                      : Eigen::Matrix3d::Identity() * 1e4;
      e.information = pipeline::SafeInverse(match_cov) + odo_info;
      e.information = 0.5 * (e.information + e.information.transpose());
      e.kind = last_match_usable ? EdgeKind::kScanMatch : EdgeKind::kOdometry;
      optimizer.AddEdge(e);
      cov_last_keyframe = pipeline::PropagateCovariance(cov_last_keyframe, T_prev, e.measurement,
                                                        pipeline::SafeInverse(e.information));
    }
    keyframes.push_back(std::move(kf));
    ++stats.keyframes;
  }

  /// A loop-closure candidate's submap, in the candidate's frame.
  PointCloud2 Submap(std::size_t center) const {
    const std::size_t w = static_cast<std::size_t>(config.loop_closure.submap_half_width);
    const std::size_t lo = center > w ? center - w : 0;
    const std::size_t hi = std::min(keyframes.size() - 1, center + w);
    return MergeKeyframes(lo, hi, KeyframePose(center).inverse(), config.loop_closure.submap_radius);
  }

  /// Verifies candidate keyframe `c` against the newest keyframe; adds the edge when accepted.
  /// Within a small uncertainty ICP from the estimate suffices; otherwise a correlative
  /// branch-and-bound search over the uncertainty window brings ICP into its basin.
  bool TryLoopClosure(std::size_t c, double sigma_xy, double sigma_theta) {
    const LoopClosureOptions& lc = config.loop_closure;
    const std::size_t cur = keyframes.size() - 1;
    const Pose2 T_c = KeyframePose(c), T_cur = KeyframePose(cur);
    const Pose2 guess = T_c.between(T_cur);
    PointCloud2 submap = Submap(c);
    ++stats.loop_candidates;

    Pose2 start = guess;
    double score = 1.0;
    const bool search = sigma_xy > lc.icp_only_sigma || sigma_theta > lc.icp_only_sigma_theta;
    if (search) {
      CorrelativeOptions co;
      co.linear_window = std::clamp(lc.window_sigmas * sigma_xy, lc.min_linear_window, lc.max_linear_window);
      co.angular_window =
          std::clamp(lc.window_sigmas * sigma_theta, lc.min_angular_window, lc.max_angular_window);
      co.min_score = lc.min_correlative_score;
      const LikelihoodGrid grid = BuildLikelihoodGrid(submap, lc.grid);
      const CorrelativeResult cr = MatchCorrelative(keyframes[cur].points, grid, guess, co);
      if (!cr.found) {
        ++stats.loop_rejected_icp;
        return false;
      }
      start = cr.T_target_source;
      score = cr.score;
    }
    const KdTree2 target(std::move(submap));
    const IcpResult best = Align(keyframes[cur].points, target, start, config.loop_icp);
    if (!UsableMatch(best) || best.inlier_ratio < lc.min_inlier_ratio || best.rmse > lc.max_rmse) {
      ++stats.loop_rejected_icp;
      return false;
    }
    // A degenerate match (a corridor seen from inside) fixes nothing along the corridor's
    // axis, and ICP slides there to wherever the submap ends: keep only what it observes
    // (the lateral offset and the heading), with the estimate's value and no information
    // along the axis.
    Pose2 measured = best.T_target_source;
    Eigen::Matrix3d meas_cov = pipeline::MatchCovariance(best.information, config.match_noise);
    if (best.degeneracy.degenerate) {
      if (!lc.accept_degenerate) {
        ++stats.loop_rejected_degenerate;
        return false;
      }
      const Eigen::Vector2d w = best.degeneracy.weakest_translation.normalized();
      measured = pipeline::RemoveDegenerateMotion(guess, measured, w);
      meas_cov.topLeftCorner<2, 2>() += 1e4 * w * w.transpose();
    }
    // Consistency with the graph: the measured relative pose against the current estimate,
    // with the current pose's uncertainty (rotated into the candidate's frame) and the match's.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R.topLeftCorner<2, 2>() = T_c.rotation().transpose();
    const Eigen::Matrix3d cov = lc.uncertainty_scale * (R * cov_last_keyframe * R.transpose()) + meas_cov;
    Eigen::Vector3d r = measured.vector() - guess.vector();
    r.z() = NormalizeAngle(r.z());
    const double chi2 = r.dot(pipeline::SafeInverse(cov) * r);
    if (debug) {
      std::fprintf(stderr, "loop cur=%zu cand=%zu sxy=%.3f sth=%.3f search=%d score=%.2f r=[%.3f %.3f %.3f] inl=%.2f rmse=%.3f chi2=%.1f\n",
                   cur, c, sigma_xy, sigma_theta, search, score, r.x(), r.y(), r.z(), best.inlier_ratio, best.rmse, chi2);
    }
    if (!(chi2 <= lc.chi2_gate)) {
      ++stats.loop_rejected_gate;
      return false;
    }
    Edge e;
    e.from = keyframes[c].id;
    e.to = keyframes[cur].id;
    e.measurement = measured;
    e.information = pipeline::SafeInverse(meas_cov);
    e.information = 0.5 * (e.information + e.information.transpose());
    e.kind = EdgeKind::kLoopClosure;
    optimizer.AddEdge(e);
    closures.push_back({e.from, e.to, best.inlier_ratio, best.rmse, chi2});
    ++stats.loop_closures;
    if (best.degeneracy.degenerate) ++stats.loop_degenerate_partial;
    return true;
  }

  void SearchLoopClosures() {
    const LoopClosureOptions& lc = config.loop_closure;
    if (!lc.enabled || keyframes.size() < 2) return;
    const auto t0 = Clock::now();
    const std::size_t cur = keyframes.size() - 1;
    const Pose2 T_cur = KeyframePose(cur);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov_last_keyframe.topLeftCorner<2, 2>());
    const double scale = std::sqrt(lc.uncertainty_scale);
    const double sigma = scale * std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
    const double sigma_theta = scale * std::sqrt(std::max(0.0, cov_last_keyframe(2, 2)));
    const double radius = std::min(lc.max_radius, lc.base_radius + lc.sigma_scale * sigma);
    std::vector<std::pair<double, std::size_t>> candidates;
    for (std::size_t k = 0; k < cur; ++k) {
      if (keyframes[cur].path_distance - keyframes[k].path_distance < lc.min_path_distance) break;
      const double d = (KeyframePose(k).translation() - T_cur.translation()).norm();
      if (d <= radius) candidates.emplace_back(d, k);
    }
    // One candidate per earlier traversal of this place: split the candidates (in keyframe
    // order) where the keyframe sequence breaks, keep the nearest of each run, and skip runs
    // a closure tied to the graph within the last few keyframes.
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.second < b.second; });
    const std::size_t gap = 2 * static_cast<std::size_t>(lc.submap_half_width) + 1;
    std::vector<std::pair<double, std::size_t>> runs;  // (distance, keyframe) nearest per run
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const bool new_run = i == 0 || candidates[i].second - candidates[i - 1].second > gap;
      if (new_run) {
        runs.push_back(candidates[i]);
      } else if (candidates[i].first < runs.back().first) {
        runs.back() = candidates[i];
      }
    }
    std::sort(runs.begin(), runs.end());
    std::vector<std::size_t> chosen;
    for (const auto& [d, k] : runs) {
      if (static_cast<int>(chosen.size()) >= lc.max_candidates) break;
      bool recently_closed = false;
      for (auto it = closures.rbegin(); it != closures.rend(); ++it) {
        const auto to = static_cast<std::size_t>(it->to.value), from = static_cast<std::size_t>(it->from.value);
        if (cur - to > static_cast<std::size_t>(lc.skip_after_closure)) break;
        if ((from > k ? from - k : k - from) <= gap) recently_closed = true;
      }
      if (!recently_closed) chosen.push_back(k);
    }
    bool accepted = false;
    for (std::size_t k : chosen) accepted |= TryLoopClosure(k, sigma, sigma_theta);
    stats.loop_search_s += Seconds(t0);
    if (accepted) Reoptimize();
  }

  void Reoptimize() {
    const auto t0 = Clock::now();
    const std::size_t cur = keyframes.size() - 1;
    const Pose2 before = KeyframePose(cur);
    optimizer.Optimize();
    // The back end updates poses additively in the world frame: its marginal is world-frame.
    cov_last_keyframe = optimizer.MarginalCovariance(keyframes[cur].id);
    const double ms = 1e3 * Seconds(t0);
    stats.optimization_ms.push_back(ms);
    stats.optimize_s += ms * 1e-3;
    ++stats.optimizations;
    // Move the tracking frame with the newest keyframe and rebuild the local map.
    T_world_last = KeyframePose(cur) * before.between(T_world_last);
    RebuildLocalMap();
  }

  void Warn(const std::string& w) {
    if (std::find(stats.warnings.begin(), stats.warnings.end(), w) == stats.warnings.end()) {
      stats.warnings.push_back(w);
    }
  }

  void AddScan(const LaserScan& scan) {
    const std::size_t index = scans.size();
    ++stats.scans;
    if (index == 0) stats.first_timestamp = scan.timestamp;
    stats.last_timestamp = scan.timestamp;
    if (scan.timestamp < last_timestamp) {
      ++stats.timestamps_backwards;
      Warn("scan timestamps step backwards; scans processed in file order");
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
      AddKeyframe(index, scan.timestamp, std::move(points), T_world_last);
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
    if (enough) {
      const IcpResult r = Align(points, *local_map, guess, config.tracking_icp);
      if (UsableMatch(r)) {
        const Eigen::Matrix3d odo_info =
            pipeline::SafeInverse(pipeline::OdometryCovariance(delta, config.odometry_noise));
        Pose2 icp_pose = r.T_target_source;
        if (r.degeneracy.degenerate) {
          // Along a corridor's axis ICP slides freely: keep odometry's motion in that direction.
          icp_pose = pipeline::RemoveDegenerateMotion(guess, icp_pose, r.degeneracy.weakest_translation);
        }
        T_world = pipeline::FuseWithOdometry(icp_pose, r.information, guess, odo_info);
        last_match_information = r.information;
        last_match_usable = true;
        if (r.degeneracy.degenerate) ++stats.degenerate_matches;
      } else {
        ++stats.tracking_icp_failures;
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
      AddKeyframe(index, scan.timestamp, std::move(points), T_world);
      RebuildLocalMap();
      SearchLoopClosures();
    }
    const std::size_t kf = keyframes.size() - 1;
    scans.push_back({scan.timestamp, kf, KeyframePose(kf).between(T_world_last)});
  }

  /// Dense refinement after the online pass: with loops closed the estimate is good enough
  /// for ICP from it alone, so every keyframe is matched against the earlier traversals that
  /// now lie within refine_radius, including those whose closure was missed online because
  /// the drift was too large at the time.
  std::size_t RefineClosures() {
    const LoopClosureOptions& lc = config.loop_closure;
    std::size_t added = 0;
    std::unordered_set<std::uint64_t> linked;
    auto key = [](std::size_t a, std::size_t b) {
      return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    };
    for (const Edge& e : optimizer.graph().edges()) {
      linked.insert(key(static_cast<std::size_t>(e.from.value), static_cast<std::size_t>(e.to.value)));
    }
    const std::size_t gap = 2 * static_cast<std::size_t>(lc.submap_half_width) + 1;
    std::vector<Edge> new_edges;
    for (std::size_t cur = 1; cur < keyframes.size(); cur += static_cast<std::size_t>(lc.refine_stride)) {
      const Pose2 T_cur = KeyframePose(cur);
      std::vector<std::pair<double, std::size_t>> runs;
      std::size_t last = SIZE_MAX;
      for (std::size_t k = 0; k < cur; ++k) {
        if (keyframes[cur].path_distance - keyframes[k].path_distance < lc.min_path_distance) break;
        const double d = (KeyframePose(k).translation() - T_cur.translation()).norm();
        if (d > lc.refine_radius) continue;
        if (last == SIZE_MAX || k - last > gap) {
          runs.emplace_back(d, k);
        } else if (d < runs.back().first) {
          runs.back() = {d, k};
        }
        last = k;
      }
      std::sort(runs.begin(), runs.end());
      int tried = 0;
      for (const auto& [d, c] : runs) {
        if (tried++ >= lc.max_candidates) break;
        bool near_linked = false;
        for (std::size_t o = (c >= gap ? c - gap : 0); o <= c + gap && !near_linked; ++o) {
          near_linked = linked.count(key(o, cur)) != 0;
        }
        if (near_linked) continue;
        const Pose2 guess = KeyframePose(c).between(T_cur);
        const KdTree2 target(Submap(c));
        const IcpResult r = Align(keyframes[cur].points, target, guess, config.loop_icp);
        if (!UsableMatch(r) || r.inlier_ratio < lc.min_inlier_ratio || r.rmse > lc.max_rmse) continue;
        const Pose2 correction = guess.between(r.T_target_source);
        if (correction.translation().norm() > lc.refine_max_correction ||
            std::abs(correction.theta()) > lc.refine_max_correction_theta) {
          continue;
        }
        Edge e;
        e.from = keyframes[c].id;
        e.to = keyframes[cur].id;
        e.measurement = r.T_target_source;
        e.information = pipeline::SafeInverse(pipeline::MatchCovariance(r.information, config.match_noise));
        e.information = 0.5 * (e.information + e.information.transpose());
        e.kind = EdgeKind::kLoopClosure;
        new_edges.push_back(e);
        linked.insert(key(c, cur));
        closures.push_back({e.from, e.to, r.inlier_ratio, r.rmse, 0.0});
        ++added;
      }
    }
    for (const Edge& e : new_edges) optimizer.AddEdge(e);
    return added;
  }

  void Finish() {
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

  std::vector<std::size_t> pending_before_start;
};

SlamPipeline::SlamPipeline(PipelineConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
SlamPipeline::~SlamPipeline() = default;
void SlamPipeline::AddScan(const LaserScan& scan) { impl_->AddScan(scan); }
void SlamPipeline::Finish() { impl_->Finish(); }

Trajectory SlamPipeline::trajectory() const {
  Trajectory t;
  t.reserve(impl_->scans.size());
  for (const ScanPlacement& s : impl_->scans) {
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
