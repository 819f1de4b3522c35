// SPDX-License-Identifier: MIT
#include "loop_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "loop_match.h"
#include "motion_model.h"
#include "slam2d/backend/se2_error.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "submap_cache.h"

namespace slam2d::pipeline {
namespace {

/// Candidate targets kept while a region is searched.
constexpr std::size_t kCachedSubmaps = 8;

/// Sorted keyframe indices split into runs no more than `gap` apart: the traversals.
std::vector<std::vector<std::size_t>> Traversals(const std::vector<std::size_t>& sorted,
                                                 std::size_t gap) {
  std::vector<std::vector<std::size_t>> runs;
  for (const std::size_t k : sorted) {
    if (runs.empty() || k - runs.back().back() > gap) runs.emplace_back();
    runs.back().push_back(k);
  }
  return runs;
}

/// The keyframe of `run` nearest keyframe `k` in the current estimate.
std::size_t NearestOf(const KeyframeGraph& graph, const std::vector<std::size_t>& run,
                      std::size_t k) {
  const Eigen::Vector2d p = graph.pose(k).translation();
  std::size_t best = run.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (const std::size_t c : run) {
    const double d = (graph.pose(c).translation() - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// The closure of keyframe `cur` to keyframe `c` over the repair window, if every check passes.
std::optional<RefinedClosure> Search(const KeyframeGraph& graph, std::size_t c, std::size_t cur,
                                     const PipelineConfig& config, SubmapCache& submaps) {
  const LoopClosureOptions& lc = config.loop_closure;
  const Pose2 guess = graph.pose(c).between(graph.pose(cur));
  const SubmapExtent extent{lc.reverse_submap_back > 0 && ReversePass(guess), 0.0};
  CandidateTarget& target = submaps.Get(graph, c, extent);
  if (target.points().empty()) return std::nullopt;
  const PointCloud2& points = graph[cur].points;
  const CorrelativeResult cr =
      MatchCorrelative(points, target.grid(), guess,
                       LoopSearchWindow(lc.repair_window, lc.repair_angular_window, lc));
  // A wide window over a building's repeating structure: a placement that also fits elsewhere
  // is not trusted.
  if (!cr.found || cr.ambiguous) return std::nullopt;
  const IcpResult r = Align(points, target.tree(), cr.T_target_source, config.loop_icp);
  if (!GoodLoopMatch(r, lc) || r.degeneracy.degenerate) return std::nullopt;
  if (FreeSpaceConflict(graph, c, cur, r.T_target_source, lc, extent) >
      lc.max_free_space_conflict) {
    return std::nullopt;
  }
  const Eigen::Matrix3d cov = MatchCovariance(r.information, config.match_noise);
  const Edge e = LoopEdge(graph, c, cur, r.T_target_source, cov);
  return RefinedClosure{e, {e.from, e.to, r.inlier_ratio, r.rmse, 0.0}, false};
}

/// `graph` with `closures` added, optimised as online, then as finally: the final kernel
/// alone would turn the new closures down as the edges with the largest errors, at the
/// estimate they correct.
PoseGraph WithClosures(const PoseGraph& graph, const std::vector<RefinedClosure>& closures,
                       const OptimizerOptions& online, const OptimizerOptions& final_options) {
  PoseGraph with = graph;
  for (const RefinedClosure& r : closures) with.AddEdge(r.edge);
  Optimize(with, online);
  Optimize(with, final_options);
  return with;
}

std::vector<Pose2> Poses(const PoseGraph& g) {
  std::vector<Pose2> poses;
  poses.reserve(g.numNodes());
  for (const auto& n : g.nodes()) poses.push_back(n.pose);
  return poses;
}

}  // namespace

MapConsistency CheckKeyframes(const KeyframeGraph& graph, const std::vector<Pose2>& poses,
                              const MapConsistencyOptions& options) {
  std::vector<ConsistencyKeyframe> keyframes;
  keyframes.reserve(graph.size());
  for (std::size_t k = 0; k < graph.size(); ++k) {
    keyframes.push_back({graph[k].timestamp, poses[k], &graph[k].view});
  }
  return CheckMapConsistency(keyframes, options);
}

LoopRepair RepairMissedLoops(const KeyframeGraph& graph, const MapConsistency& found,
                             const PipelineConfig& config, const OptimizerOptions& final_options) {
  const LoopClosureOptions& lc = config.loop_closure;
  const std::size_t gap = TraversalGap(lc);
  const std::size_t stride = static_cast<std::size_t>(std::max(1, lc.repair_stride));
  LoopRepair out;
  // Consecutive keyframes of a pass search mostly the same few keyframes of the other.
  SubmapCache submaps(lc, config.local_map.voxel_size, kCachedSubmaps);
  std::map<std::pair<std::size_t, std::size_t>, std::optional<RefinedClosure>> searched;
  PoseGraph trial = graph.graph();
  MapConsistency before = found;
  for (const InconsistentRegion& region : found.regions) {
    std::vector<RefinedClosure> closures;
    for (const auto& hits : Traversals(region.keyframes, gap)) {
      for (const auto& seen : Traversals(region.viewers, gap)) {
        // The later traversal is matched against the earlier one, far enough back along the path.
        const bool hits_later = hits.front() > seen.back();
        const auto& later = hits_later ? hits : seen;
        const auto& earlier = hits_later ? seen : hits;
        if (later.front() <= earlier.back()) continue;  // interleaved: the same pass
        if (graph[later.front()].path_distance - graph[earlier.back()].path_distance <
            lc.min_path_distance) {
          continue;
        }
        for (std::size_t i = 0; i < later.size(); i += stride) {
          const std::size_t cur = later[i];
          // As the refinement: a resumed session's keyframes were repaired when it was mapped.
          if (cur < graph.first_of_run()) continue;
          // Regions of one place share keyframes: a pair is searched once.
          const std::pair<std::size_t, std::size_t> pair{NearestOf(graph, earlier, cur), cur};
          auto [it, is_new] = searched.try_emplace(pair);
          if (is_new) {
            ++out.searched;
            it->second = Search(graph, pair.first, cur, config, submaps);
          }
          if (it->second) closures.push_back(*it->second);
        }
      }
    }
    if (static_cast<int>(closures.size()) < lc.repair_min_closures) continue;
    PoseGraph with = WithClosures(trial, closures, config.optimizer, final_options);
    // A closure that disagrees with the others once they are optimised in is a look-alike (a
    // door period along a corridor): it is left out and the rest optimised in again.
    const auto disagrees = [&](const RefinedClosure& r) {
      const Edge& e = r.edge;
      const Eigen::Vector3d err =
          EdgeError(with.node(e.from).pose, with.node(e.to).pose, e.measurement);
      return err.head<2>().norm() > lc.context_agreement ||
             std::abs(NormalizeAngle(err.z())) > lc.context_agreement_theta;
    };
    const std::size_t matched = closures.size();
    closures.erase(std::remove_if(closures.begin(), closures.end(), disagrees), closures.end());
    out.rejected_as_outliers += matched - closures.size();
    if (static_cast<int>(closures.size()) < lc.repair_min_closures) continue;
    if (closures.size() < matched) {
      with = WithClosures(trial, closures, config.optimizer, final_options);
    }
    // Kept only if the map, optimised with them, contradicts itself much less.
    const MapConsistency after = CheckKeyframes(graph, Poses(with), config.map_consistency);
    if (2 * after.contradicted > before.contradicted ||
        after.regions.size() >= before.regions.size()) {
      out.rejected_by_map_check += closures.size();
      continue;
    }
    trial = std::move(with);
    before = after;
    for (RefinedClosure& r : closures) out.closures.push_back(std::move(r));
  }
  return out;
}

}  // namespace slam2d::pipeline
