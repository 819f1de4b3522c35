// SPDX-License-Identifier: MIT
#include "loop_match.h"

#include <algorithm>

#include "motion_model.h"

namespace slam2d::pipeline {

PointCloud2 CandidateSubmap(const KeyframeGraph& graph, std::size_t center,
                            const LoopClosureOptions& options, double voxel_size) {
  const std::size_t w = static_cast<std::size_t>(options.submap_half_width);
  const std::size_t lo = center > w ? center - w : 0;
  const std::size_t hi = std::min(graph.size() - 1, center + w);
  return graph.Merge(lo, hi, graph.pose(center).inverse(), options.submap_radius, voxel_size);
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
