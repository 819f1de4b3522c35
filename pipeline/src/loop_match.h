// SPDX-License-Identifier: MIT
// What the online loop closer and the refinement after it share: a candidate's submap and
// the edge an accepted match becomes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "keyframe_graph.h"
#include "slam2d/frontend/correlative_matcher.h"

namespace slam2d::pipeline {

inline bool UsableMatch(const IcpResult& r) {
  return r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
}

/// A loop-closure match good enough to keep: usable, with min_inlier_ratio and max_rmse.
inline bool GoodLoopMatch(const IcpResult& r, const LoopClosureOptions& options) {
  return UsableMatch(r) && r.inlier_ratio >= options.min_inlier_ratio &&
         r.rmse <= options.max_rmse;
}

/// The correlative search of a loop-closure candidate over these half widths, with loop
/// closure's minimum score and ambiguity test.
inline CorrelativeOptions LoopSearchWindow(double linear_window, double angular_window,
                                           const LoopClosureOptions& options) {
  CorrelativeOptions co;
  co.linear_window = linear_window;
  co.angular_window = angular_window;
  co.min_score = options.min_correlative_score;
  co.ambiguity_distance = options.ambiguity_distance;
  co.ambiguity_ratio = options.ambiguity_ratio;
  return co;
}

/// How far a candidate's submap reaches beyond its usual keyframes.
struct SubmapExtent {
  /// A pass seen the other way round (ReversePass): at least reverse_submap_back keyframes back.
  bool reverse = false;
  /// m of path: on each side at least the keyframes within it (submap_window_reach).
  double reach = 0.0;
};

/// The keyframes [first, last] of `center`'s submap: it and submap_half_width neighbours on
/// each side, of the same run (a resumed session's keyframes and this run's are not neighbours),
/// and as far as `extent` says.
std::pair<std::size_t, std::size_t> SubmapRange(const KeyframeGraph& graph, std::size_t center,
                                                const LoopClosureOptions& options,
                                                const SubmapExtent& extent = {});

/// A loop-closure candidate's submap, in the candidate's frame: its keyframes (SubmapRange),
/// points within submap_radius, voxel-filtered.
PointCloud2 CandidateSubmap(const KeyframeGraph& graph, std::size_t center,
                            const LoopClosureOptions& options, double voxel_size,
                            const SubmapExtent& extent = {});

/// Whether the current keyframe sees a candidate's pass the other way round: their headings,
/// `T_candidate_current`'s, more than 135 degrees apart (a pass round a right-angle corner, 90
/// degrees, is not one).
inline bool ReversePass(const Pose2& T_candidate_current) {
  return std::abs(NormalizeAngle(T_candidate_current.theta())) > 0.75 * std::numbers::pi;
}

/// Keyframes more than this many indices apart belong to different traversals of a place
/// (2 * submap_half_width + 1: their submaps do not overlap).
inline std::size_t TraversalGap(const LoopClosureOptions& options) {
  return 2 * static_cast<std::size_t>(options.submap_half_width) + 1;
}

/// No place's own radius (NearestOfEachRun).
struct NoReach {
  double operator()(std::size_t) const { return std::numeric_limits<double>::infinity(); }
};

/// Of places 0 .. count - 1 (keyframes in the order made) within `radius` by `distance`, the
/// nearest of each run of them no more than `gap` apart, as (distance, index), nearest first.
/// With `reach`, each place k also within its own radius reach(k) (asked only where
/// distance(k) <= radius).
template <typename Distance, typename Reach = NoReach>
std::vector<std::pair<double, std::size_t>> NearestOfEachRun(std::size_t count, std::size_t gap,
                                                             Distance&& distance, double radius,
                                                             Reach&& reach = Reach{}) {
  std::vector<std::pair<double, std::size_t>> runs;
  std::size_t last = SIZE_MAX;
  for (std::size_t k = 0; k < count; ++k) {
    const double d = distance(k);
    if (d > radius || d > reach(k)) continue;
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

/// The nearest keyframe of each earlier traversal within `radius` of keyframe `cur` and at least
/// min_path_distance back along the path, as (distance, keyframe), nearest first (a traversal:
/// a run of such keyframes no more than TraversalGap apart). With `reach`, each keyframe k also
/// within its own radius reach(k).
std::vector<std::pair<double, std::size_t>> NearestPerTraversal(
    const KeyframeGraph& graph, std::size_t cur, double radius, const LoopClosureOptions& options,
    const std::function<double(std::size_t)>& reach = nullptr);

/// What free space says of a closure: the larger of the fractions of keyframe `to`'s points,
/// placed by `T_from_to` in `from`'s frame, that `from` and its submap neighbours saw through
/// (MovedPoints with options.free_space), and of `from`'s points against `to`'s neighbours. A
/// right closure has few (a person, a door that moved); a scan placed a door period along a
/// corridor ends where the other traversal looked through a doorway, and sees through walls.
/// `extent`: that of `from`'s submap (SubmapRange).
double FreeSpaceConflict(const KeyframeGraph& graph, std::size_t from, std::size_t to,
                         const Pose2& T_from_to, const LoopClosureOptions& options,
                         const SubmapExtent& extent = {});

/// The loop-closure edge from keyframe `from` to `to` measuring `measured` (T_from_to) with
/// covariance `cov` (in `to`'s frame).
Edge LoopEdge(const KeyframeGraph& graph, std::size_t from, std::size_t to, const Pose2& measured,
              const Eigen::Matrix3d& cov);

}  // namespace slam2d::pipeline
