// SPDX-License-Identifier: MIT
#include "refiner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "loop_match.h"
#include "motion_model.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d::pipeline {
namespace {

std::uint64_t PairKey(std::size_t a, std::size_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

}  // namespace

Refinement RefineClosures(const KeyframeGraph& graph, const LoopClosureOptions& lc,
                          const IcpOptions& icp, const MatchNoiseFloor& noise, double voxel_size) {
  std::unordered_set<std::uint64_t> linked;
  for (const Edge& e : graph.graph().edges()) {
    linked.insert(
        PairKey(static_cast<std::size_t>(e.from.value), static_cast<std::size_t>(e.to.value)));
  }
  const std::size_t gap = TraversalGap(lc);
  Refinement found;
  // This run's keyframes (a resumed session's were refined when it was mapped), against all.
  for (std::size_t cur = std::max<std::size_t>(1, graph.first_of_run()); cur < graph.size();
       cur += static_cast<std::size_t>(lc.refine_stride)) {
    const Pose2 T_cur = graph.pose(cur);
    int tried = 0;
    for (const auto& [d, c] : NearestPerTraversal(graph, cur, lc.refine_radius, lc)) {
      if (tried++ >= lc.max_candidates) break;
      bool near_linked = false;
      for (std::size_t o = (c >= gap ? c - gap : 0); o <= c + gap && !near_linked; ++o) {
        near_linked = linked.count(PairKey(o, cur)) != 0;
      }
      if (near_linked) continue;
      const Pose2 guess = graph.pose(c).between(T_cur);
      const KdTree2 target(CandidateSubmap(graph, c, lc, voxel_size));
      const IcpResult r = Align(graph[cur].points, target, guess, icp);
      if (!GoodLoopMatch(r, lc)) continue;
      const Pose2 correction = guess.between(r.T_target_source);
      if (correction.translation().norm() > lc.refine_max_correction ||
          std::abs(correction.theta()) > lc.refine_max_correction_theta) {
        continue;
      }
      Pose2 measured = r.T_target_source;
      Eigen::Matrix3d cov = MatchCovariance(r.information, noise);
      // As online: a degenerate match keeps the estimate along the axis it does not observe.
      if (r.degeneracy.degenerate) {
        KeepObserved(guess, r.degeneracy.weakest_translation.normalized(), measured, cov);
      }
      if (!r.degeneracy.degenerate &&
          FreeSpaceConflict(graph, c, cur, measured, lc) > lc.max_free_space_conflict) {
        ++found.rejected_free_space;
        continue;
      }
      const Edge e = LoopEdge(graph, c, cur, measured, cov);
      found.closures.push_back({e, {e.from, e.to, r.inlier_ratio, r.rmse, 0.0}, r.degeneracy.degenerate});
      linked.insert(PairKey(c, cur));
    }
  }
  return found;
}

}  // namespace slam2d::pipeline
