// SPDX-License-Identifier: MIT
#include "loop_match.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "motion_model.h"

namespace slam2d::pipeline {

std::pair<std::size_t, std::size_t> SubmapRange(const KeyframeGraph& graph, std::size_t center,
                                                const LoopClosureOptions& options,
                                                const SubmapExtent& extent) {
  const std::size_t w = static_cast<std::size_t>(options.submap_half_width);
  // Seen the other way round, the current scan looks where the candidate's pass came from.
  const std::size_t back =
      extent.reverse ? std::max(w, static_cast<std::size_t>(options.reverse_submap_back)) : w;
  std::size_t lo = center > back ? center - back : 0, hi = std::min(graph.size() - 1, center + w);
  const std::size_t run = graph.first_of_run();
  // The keyframes of center's run: [first, end).
  const std::size_t first = run > 0 && center >= run ? run : 0;
  const std::size_t end = run > 0 && center < run ? run : graph.size();
  lo = std::max(lo, first);
  hi = std::min(hi, end - 1);
  if (extent.reach > 0.0) {
    const double at = graph[center].path_distance;
    while (lo > first && at - graph[lo - 1].path_distance <= extent.reach) --lo;
    while (hi + 1 < end && graph[hi + 1].path_distance - at <= extent.reach) ++hi;
  }
  return {lo, hi};
}

PointCloud2 CandidateSubmap(const KeyframeGraph& graph, std::size_t center,
                            const LoopClosureOptions& options, double voxel_size,
                            const SubmapExtent& extent) {
  const auto [lo, hi] = SubmapRange(graph, center, options, extent);
  return graph.Merge(lo, hi, graph.pose(center).inverse(), options.submap_radius, voxel_size);
}

std::vector<std::pair<double, std::size_t>> NearestPerTraversal(
    const KeyframeGraph& graph, std::size_t cur, double radius, const LoopClosureOptions& options,
    const std::function<double(std::size_t)>& reach) {
  // The keyframes at least min_path_distance back along the path: those before `end`.
  std::size_t end = 0;
  while (end < cur &&
         graph[cur].path_distance - graph[end].path_distance >= options.min_path_distance) {
    ++end;
  }
  const std::vector<Eigen::Vector2d>& positions = graph.positions();
  const Eigen::Vector2d t_cur = positions[cur];
  const auto distance = [&](std::size_t k) { return (positions[k] - t_cur).norm(); };
  if (!reach) return NearestOfEachRun(end, TraversalGap(options), distance, radius);
  return NearestOfEachRun(end, TraversalGap(options), distance, radius, reach);
}

namespace {

/// The fraction of keyframe `k`'s points, placed at `T_frame_k` in keyframe `center`'s frame,
/// that `center` and its submap neighbours saw through.
double SeenThroughFraction(const KeyframeGraph& graph, std::size_t k, const Pose2& T_frame_k,
                           std::size_t center, const LoopClosureOptions& options,
                           const SubmapExtent& extent) {
  const PointCloud2& points = graph[k].points;
  if (points.empty()) return 0.0;
  const auto [lo, hi] = SubmapRange(graph, center, options, extent);
  const Pose2 T_frame_world = graph.pose(center).inverse();
  std::vector<PlacedView> views;
  for (std::size_t v = lo; v <= hi; ++v) {
    views.push_back({T_frame_world * graph.pose(v), &graph[v].view});
  }
  const std::vector<std::uint8_t> moved = MovedPoints(points, T_frame_k, views, options.free_space);
  return static_cast<double>(std::count(moved.begin(), moved.end(), 1)) /
         static_cast<double>(points.size());
}

}  // namespace

double FreeSpaceConflict(const KeyframeGraph& graph, std::size_t from, std::size_t to,
                         const Pose2& T_from_to, const LoopClosureOptions& options,
                         const SubmapExtent& extent) {
  return std::max(SeenThroughFraction(graph, to, T_from_to, from, options, extent),
                  SeenThroughFraction(graph, from, T_from_to.inverse(), to, options, {}));
}

Edge LoopEdge(const KeyframeGraph& graph, std::size_t from, std::size_t to, const Pose2& measured,
              const Eigen::Matrix3d& cov) {
  Edge e;
  e.from = graph[from].id;
  e.to = graph[to].id;
  e.measurement = measured;
  e.information = SafeInverse(cov);
  e.information = 0.5 * (e.information + e.information.transpose());
  e.kind = EdgeKind::kLoopClosure;
  return e;
}

}  // namespace slam2d::pipeline
