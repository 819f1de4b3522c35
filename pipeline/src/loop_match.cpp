// SPDX-License-Identifier: MIT
#include "loop_match.h"

#include <algorithm>
#include <cstdint>

#include "motion_model.h"

namespace slam2d::pipeline {

PointCloud2 CandidateSubmap(const KeyframeGraph& graph, std::size_t center,
                            const LoopClosureOptions& options, double voxel_size) {
  const std::size_t w = static_cast<std::size_t>(options.submap_half_width);
  const std::size_t lo = center > w ? center - w : 0;
  const std::size_t hi = std::min(graph.size() - 1, center + w);
  return graph.Merge(lo, hi, graph.pose(center).inverse(), options.submap_radius, voxel_size);
}

std::vector<std::pair<double, std::size_t>> NearestPerTraversal(const KeyframeGraph& graph,
                                                                std::size_t cur, double radius,
                                                                const LoopClosureOptions& options) {
  const std::size_t gap = TraversalGap(options);
  const Pose2 T_cur = graph.pose(cur);
  std::vector<std::pair<double, std::size_t>> runs;
  std::size_t last = SIZE_MAX;
  for (std::size_t k = 0; k < cur; ++k) {
    if (graph[cur].path_distance - graph[k].path_distance < options.min_path_distance) break;
    const double d = (graph.pose(k).translation() - T_cur.translation()).norm();
    if (d > radius) continue;
    if (last == SIZE_MAX || k - last > gap) {
      runs.emplace_back(d, k);
    } else if (d < runs.back().first) {
      runs.back() = {d, k};
    }
    last = k;
  }
  std::sort(runs.begin(), runs.end());
  return runs;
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
