// SPDX-License-Identifier: MIT
#include "slam2d/pipeline/session_merge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "loop_match.h"
#include "motion_model.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/kd_tree.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {
namespace {

/// B's keyframe `kb` placed in A's map, and the alignment of B's frame that placement implies.
struct Placement {
  std::size_t kb = 0;
  Pose2 T_a_robot;
  Pose2 T_a_b;
};

bool Agree(const Pose2& x, const Pose2& y, const SessionMergeOptions& o) {
  const Pose2 d = x.between(y);
  return d.translation().norm() <= o.agreement &&
         std::abs(NormalizeAngle(d.theta())) <= o.agreement_theta;
}

std::vector<Placement> PlaceGlobally(const Session& a, const Session& b,
                                     const SessionMergeOptions& o, std::size_t& searches) {
  const Localizer localizer(a, o.localizer);
  const std::size_t n = b.keyframes.size();
  const std::size_t step =
      std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(1, o.max_global_searches)));
  std::vector<Placement> placements;
  for (std::size_t kb = 0; kb < n; kb += step) {
    ++searches;
    const GlobalPlacement g = localizer.PlacePointsGlobally(b.keyframes[kb].points);
    if (!g.found || g.ambiguous) continue;
    placements.push_back({kb, g.T_map_robot, g.T_map_robot * b.keyframes[kb].pose.inverse()});
  }
  return placements;
}

/// The placements agreeing with placement i: those whose keyframe its alignment puts where
/// their own placement did.
std::vector<std::size_t> AgreeingWith(std::size_t i, const std::vector<Placement>& p,
                                      const Session& b, const SessionMergeOptions& o) {
  std::vector<std::size_t> agreeing;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (Agree(p[i].T_a_b * b.keyframes[p[j].kb].pose, p[j].T_a_robot, o)) agreeing.push_back(j);
  }
  return agreeing;
}

/// A's keyframes [center - half width, center + half width], points within submap_radius, in
/// the center keyframe's frame, voxel-filtered (the loop closer's submap of a keyframe).
PointCloud2 Submap(const Session& a, std::size_t center, const SessionMergeOptions& o) {
  const auto hw = static_cast<std::size_t>(std::max(0, o.submap_half_width));
  const std::size_t lo = center > hw ? center - hw : 0;
  const std::size_t hi = std::min(a.keyframes.size() - 1, center + hw);
  const Pose2 T_center_map = a.keyframes[center].pose.inverse();
  const double r2 = o.submap_radius * o.submap_radius;
  PointCloud2 points;
  for (std::size_t k = lo; k <= hi; ++k) {
    const Pose2 T = T_center_map * a.keyframes[k].pose;
    for (const Eigen::Vector2d& p : a.keyframes[k].points) {
      const Eigen::Vector2d q = T * p;
      if (q.squaredNorm() <= r2) points.push_back(q);
    }
  }
  return o.voxel_size > 0.0 && !points.empty() ? VoxelDownsample(points, o.voxel_size) : points;
}

/// The nearest keyframe of each traversal of A (a run of keyframes no more than
/// 2 * submap_half_width + 1 apart) within closure_radius of `where`.
std::vector<std::size_t> NearestOfA(const Session& a, const Eigen::Vector2d& where,
                                    const SessionMergeOptions& o) {
  const std::size_t gap = 2 * static_cast<std::size_t>(std::max(0, o.submap_half_width)) + 1;
  std::vector<std::size_t> nearest;
  for (const auto& run : pipeline::NearestOfEachRun(
           a.keyframes.size(), gap,
           [&](std::size_t k) { return (a.keyframes[k].pose.translation() - where).norm(); },
           o.closure_radius)) {
    nearest.push_back(run.second);
  }
  return nearest;
}

/// ICP of B's keyframe kb, at `T_a_kb` by the alignment, against A's submap around ka.
std::optional<InterSessionClosure> Match(const Session& a, std::size_t ka, const Session& b,
                                         std::size_t kb, const Pose2& T_a_kb,
                                         std::int64_t b_offset, const SessionMergeOptions& o,
                                         Eigen::Matrix3d& cov) {
  const KdTree2 target(Submap(a, ka, o));
  const Pose2 guess = a.keyframes[ka].pose.between(T_a_kb);
  const IcpResult r = Align(b.keyframes[kb].points, target, guess, o.icp);
  const bool usable = r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
  if (!usable || r.inlier_ratio < o.min_inlier_ratio || r.rmse > o.max_rmse ||
      r.degeneracy.degenerate) {
    return std::nullopt;
  }
  const Pose2 correction = guess.between(r.T_target_source);
  if (correction.translation().norm() > o.max_correction ||
      std::abs(NormalizeAngle(correction.theta())) > o.max_correction_theta) {
    return std::nullopt;
  }
  cov = pipeline::MatchCovariance(r.information, o.match_noise);
  return InterSessionClosure{a.keyframes[ka].id, NodeId(b.keyframes[kb].id.value + b_offset),
                             r.T_target_source, r.inlier_ratio, r.rmse};
}

}  // namespace

SessionMerge MergeSessions(const Session& a, const Session& b, const SessionMergeOptions& o) {
  if (a.keyframes.empty() || b.keyframes.empty()) throw Error("merge: a session has no keyframes");
  const std::string differs = GeometryMismatch(a.laser, b.laser);
  if (!differs.empty()) throw Error("merge: the sessions were mapped with different lasers: " + differs);
  SessionMerge m;

  // B's frame in A's: the alignment the most placements agree on.
  const std::vector<Placement> placements = PlaceGlobally(a, b, o, m.global_searches);
  m.placements = placements.size();
  std::vector<std::size_t> best;
  for (std::size_t i = 0; i < placements.size(); ++i) {
    std::vector<std::size_t> agreeing = AgreeingWith(i, placements, b, o);
    if (agreeing.size() > best.size()) best = std::move(agreeing);
  }
  double path = 0.0;
  if (!best.empty()) {
    const auto [lo, hi] = std::minmax_element(best.begin(), best.end());
    path = b.keyframes[placements[*hi].kb].path_distance -
           b.keyframes[placements[*lo].kb].path_distance;
  }
  m.agreeing = best.size();
  if (static_cast<int>(best.size()) < o.min_agreeing || path < o.min_agreeing_path) {
    throw Error("merge: B does not overlap A's map: of " + std::to_string(m.global_searches) +
                " keyframes of B searched globally, " + std::to_string(m.placements) +
                " were placed unambiguously and at most " + std::to_string(best.size()) +
                " agreed on one alignment (" + std::to_string(o.min_agreeing) +
                " needed, over " + std::to_string(o.min_agreeing_path) + " m of B's path)");
  }
  // The agreeing placement whose alignment most others agree with (the first such).
  m.T_a_b = placements[best.front()].T_a_b;

  // The merged graph: A's nodes and edges, B's shifted and aligned, the closures between.
  std::int64_t max_a = 0;
  for (const SessionKeyframe& k : a.keyframes) max_a = std::max(max_a, k.id.value);
  m.b_id_offset = max_a + 1;
  PoseGraph& graph = m.graph;
  for (const SessionKeyframe& k : a.keyframes) graph.AddNode(k.id, k.pose, k.timestamp);
  for (const SessionKeyframe& k : b.keyframes) {
    graph.AddNode(NodeId(k.id.value + m.b_id_offset), m.T_a_b * k.pose, k.timestamp);
  }
  for (const Edge& e : a.edges) graph.AddEdge(e);
  for (Edge e : b.edges) {
    e.from = NodeId(e.from.value + m.b_id_offset);
    e.to = NodeId(e.to.value + m.b_id_offset);
    graph.AddEdge(e);
  }
  for (const NodeId id : a.fixed) graph.SetFixed(id);
  const auto stride = static_cast<std::size_t>(std::max(1, o.closure_stride));
  for (std::size_t kb = 0; kb < b.keyframes.size(); kb += stride) {
    const Pose2 T_a_kb = m.T_a_b * b.keyframes[kb].pose;
    for (const std::size_t ka : NearestOfA(a, T_a_kb.translation(), o)) {
      Eigen::Matrix3d cov;
      const std::optional<InterSessionClosure> c = Match(a, ka, b, kb, T_a_kb, m.b_id_offset, o, cov);
      if (!c) continue;
      Edge e;
      e.from = c->a;
      e.to = c->b;
      e.measurement = c->measured;
      e.information = pipeline::SafeInverse(cov);
      e.information = 0.5 * (e.information + e.information.transpose());
      e.kind = EdgeKind::kLoopClosure;
      graph.AddEdge(e);
      m.closures.push_back(*c);
    }
  }
  if (m.closures.empty()) {
    throw Error("merge: B's keyframes, aligned by its global placements, matched none of A's");
  }
  // Levenberg-Marquardt with its Gauss-Newton watchdog (the optimiser's defaults): B starts
  // off by the alignment's error, farther than a run's final optimisation starts.
  OptimizerOptions opt;
  opt.SetKernel(EdgeKind::kLoopClosure, o.kernel);
  opt.solver = Solver::kLevenbergMarquardt;
  opt.max_iterations = o.iterations;
  m.summary = Optimize(graph, opt);

  // The merged session: keyframes at the optimised poses, B's path continuing A's.
  Session& s = m.merged;
  s.laser = a.laser;
  s.config_yaml = a.config_yaml;
  s.keyframes = a.keyframes;
  const double path_offset = a.keyframes.back().path_distance;
  for (SessionKeyframe k : b.keyframes) {
    k.id = NodeId(k.id.value + m.b_id_offset);
    k.path_distance += path_offset;
    s.keyframes.push_back(std::move(k));
  }
  for (SessionKeyframe& k : s.keyframes) k.pose = graph.node(k.id).pose;
  s.edges = graph.edges();
  s.fixed = a.fixed;
  return m;
}

}  // namespace slam2d
