// SPDX-License-Identifier: MIT
#include "keyframe_graph.h"

#include <cmath>
#include <limits>
#include <utility>

#include "motion_model.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d::pipeline {

KeyframeGraph::KeyframeGraph(const PipelineConfig& config)
    : odometry_noise_(config.odometry_noise),
      constant_velocity_noise_(config.motion_prior.constant_velocity_noise),
      match_noise_(config.match_noise),
      loop_(config.loop_closure),
      optimizer_(config.optimizer) {}

void KeyframeGraph::Add(KeyframeInput input) {
  Keyframe kf;
  kf.moved_points = std::move(input.moved_points);
  kf.view = std::move(input.view);
  kf.id = NodeId(static_cast<std::int64_t>(keyframes_.size()));
  kf.scan_index = input.scan_index;
  kf.timestamp = input.timestamp;
  kf.points = std::move(input.points);
  kf.path_distance = input.path_distance + path_offset_;
  optimizer_.AddNode(kf.id, input.T_world, input.timestamp);
  if (keyframes_.empty()) {
    optimizer_.SetFixed(kf.id);
  } else if (keyframes_.size() == first_of_run_) {
    TieToSession(kf, input.T_world);
  } else {
    const Keyframe& prev = keyframes_.back();
    const Pose2 T_prev = optimizer_.pose(prev.id);
    Edge e;
    e.from = prev.id;
    e.to = kf.id;
    e.measurement = T_prev.between(input.T_world);
    const Eigen::Matrix3d odo_info = SafeInverse(OdometryCovariance(
        e.measurement, input.by_odometry ? odometry_noise_ : constant_velocity_noise_));
    const bool matched = input.match_information.has_value();
    const Eigen::Matrix3d match_cov = matched
                                          ? MatchCovariance(*input.match_information, match_noise_)
                                          : Eigen::Matrix3d::Identity() * 1e4;
    e.information = SafeInverse(match_cov) + odo_info;
    e.information = 0.5 * (e.information + e.information.transpose());
    e.kind = matched ? EdgeKind::kScanMatch : EdgeKind::kOdometry;
    optimizer_.AddEdge(e);
    kf.edge_cov = SafeInverse(e.information);
    kf.search_edge_cov = kf.edge_cov + DriftCovariance(e.measurement, loop_);
    newest_cov_ = PropagateCovariance(newest_cov_, T_prev, e.measurement, kf.edge_cov);
    search_cov_ = PropagateCovariance(search_cov_, T_prev, e.measurement, kf.search_edge_cov);
  }
  keyframes_.push_back(std::move(kf));
}

void KeyframeGraph::Resume(Session session, const Eigen::Matrix3d& start_cov) {
  if (!keyframes_.empty()) throw Error("KeyframeGraph::Resume after keyframes were added");
  if (session.keyframes.empty()) throw Error("resume: the session has no keyframes");
  for (SessionKeyframe& s : session.keyframes) {
    if (s.id.value != static_cast<std::int64_t>(keyframes_.size())) {
      throw Error("resume: the session's keyframe ids are not 0, 1, 2, ... in order");
    }
    Keyframe kf;
    kf.id = s.id;
    kf.scan_index = s.scan_index;
    kf.timestamp = s.timestamp;
    kf.points = std::move(s.points);
    kf.moved_points = std::move(s.moved_points);
    kf.view = std::move(s.view);
    kf.path_distance = s.path_distance;
    kf.edge_cov = s.edge_cov;
    // A session keyframe without a chain edge into it (the first of each of its runs) has
    // none; the drift model's part from the poses (the edge's measurement is not stored).
    if (!keyframes_.empty() && !s.edge_cov.isZero()) {
      const Pose2 delta = optimizer_.pose(keyframes_.back().id).between(s.pose);
      kf.search_edge_cov = s.edge_cov + DriftCovariance(delta, loop_);
    }
    optimizer_.AddNode(kf.id, s.pose, s.timestamp);
    keyframes_.push_back(std::move(kf));
  }
  for (const Edge& e : session.edges) optimizer_.AddEdge(e);
  for (const NodeId id : session.fixed) optimizer_.SetFixed(id);
  first_of_run_ = keyframes_.size();
  path_offset_ = keyframes_.back().path_distance + loop_.min_path_distance;
  start_cov_ = start_cov;
  ++pose_version_;
}

void KeyframeGraph::TieToSession(const Keyframe& kf, const Pose2& T_world) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < first_of_run_; ++k) {
    const double d = (pose(k).translation() - T_world.translation()).squaredNorm();
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  Edge e;
  e.from = keyframes_[nearest].id;
  e.to = kf.id;
  e.measurement = pose(nearest).between(T_world);
  e.information = SafeInverse(start_cov_);
  e.information = 0.5 * (e.information + e.information.transpose());
  e.kind = EdgeKind::kLoopClosure;
  optimizer_.AddEdge(e);
  links_.push_back({nearest, keyframes_.size(), start_cov_});
  // The search starts from the localisation's uncertainty, in the world frame.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() = T_world.rotation();
  newest_cov_ = R * start_cov_ * R.transpose();
  search_cov_ = loop_.uncertainty_scale * newest_cov_;
}

void KeyframeGraph::AddLoopClosure(const Edge& edge, const LoopClosure& closure) {
  optimizer_.AddEdge(edge);
  closures_.push_back(closure);
  links_.push_back({static_cast<std::size_t>(edge.from.value),
                    static_cast<std::size_t>(edge.to.value), SafeInverse(edge.information)});
}

const std::vector<Eigen::Vector2d>& KeyframeGraph::positions() const {
  if (positions_version_ != pose_version_) {
    positions_.clear();
    positions_version_ = pose_version_;
  }
  for (std::size_t k = positions_.size(); k < keyframes_.size(); ++k) {
    positions_.push_back(pose(k).translation());
  }
  return positions_;
}

ChainView KeyframeGraph::chain_view() const {
  return {[this](std::size_t k) { return pose(k); },
          [this](std::size_t k) { return keyframes_[k].search_edge_cov; }};
}

void KeyframeGraph::Reoptimize() {
  optimizer_.Optimize();
  ++pose_version_;
  // The back end updates poses additively in the world frame: its marginal is world-frame.
  newest_cov_ = optimizer_.MarginalCovariance(keyframes_.back().id);
  search_cov_ = loop_.uncertainty_scale * newest_cov_;
}

void KeyframeGraph::Optimize(const OptimizerOptions& options) {
  optimizer_.Optimize(options);
  ++pose_version_;
}

PointCloud2 KeyframeGraph::Merge(std::size_t first, std::size_t last, const Pose2& T_frame_world,
                                 double radius, double voxel_size, bool with_moved) const {
  const double radius_sq = radius * radius;
  PointCloud2 merged;
  auto add = [&](const PointCloud2& cloud, const Pose2& T) {
    // T * p with the rotation's sine and cosine taken once per keyframe (same arithmetic).
    const double c = std::cos(T.theta()), s = std::sin(T.theta());
    for (const auto& p : cloud) {
      const Eigen::Vector2d q(T.x() + c * p.x() - s * p.y(), T.y() + s * p.x() + c * p.y());
      if (q.squaredNorm() <= radius_sq) merged.push_back(q);
    }
  };
  for (std::size_t k = first; k <= last; ++k) {
    const Pose2 T = T_frame_world * pose(k);
    add(keyframes_[k].points, T);
    if (with_moved) add(keyframes_[k].moved_points, T);
  }
  if (voxel_size > 0.0 && !merged.empty()) merged = VoxelDownsample(merged, voxel_size);
  return merged;
}

}  // namespace slam2d::pipeline
