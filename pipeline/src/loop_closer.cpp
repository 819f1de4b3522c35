// SPDX-License-Identifier: MIT
#include "loop_closer.h"

#include <algorithm>
#include <cmath>

#include "loop_match.h"
#include "motion_model.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d::pipeline {
namespace {

/// Where ICP starts from for a candidate: the estimate, or the correlative search's best
/// placement over the uncertainty window.
struct IcpStart {
  bool searched = false;
  bool found = true;
  Pose2 pose;
  double score = 1.0;
  Eigen::Vector2d ambiguity = Eigen::Vector2d::Zero();  ///< best to second peak, candidate frame
  CorrelativeOptions window;
};

/// m, the half width of the correlative search of a candidate with these stds; 0 when ICP
/// from the estimate suffices.
double LinearWindow(double sigma_xy, double sigma_theta, const LoopClosureOptions& lc) {
  if (sigma_xy <= lc.icp_only_sigma && sigma_theta <= lc.icp_only_sigma_theta) return 0.0;
  return std::clamp(lc.window_sigmas * sigma_xy, lc.min_linear_window, lc.max_linear_window);
}

/// `linear_window`: LinearWindow's (0: ICP from the estimate).
IcpStart FindIcpStart(const PointCloud2& points, CandidateTarget& target, const Pose2& guess,
                      double linear_window, double sigma_theta, const LoopClosureOptions& lc) {
  IcpStart s;
  s.pose = guess;
  s.searched = linear_window > 0.0;
  if (!s.searched) return s;
  s.window = LoopSearchWindow(
      linear_window,
      std::clamp(lc.window_sigmas * sigma_theta, lc.min_angular_window, lc.max_angular_window), lc);
  const CorrelativeResult cr = MatchCorrelative(points, target.grid(), guess, s.window);
  s.found = cr.found;
  if (!cr.found) return s;
  s.pose = cr.T_target_source;
  s.score = cr.score;
  if (cr.ambiguous) s.ambiguity = cr.second.translation() - cr.T_target_source.translation();
  return s;
}

void Describe(const IcpStart& start, std::size_t current, std::size_t candidate, double sigma_xy,
              double sigma_theta, LoopCandidateEvent& event) {
  event.current = current;
  event.candidate = candidate;
  event.sigma_xy = sigma_xy;
  event.sigma_theta = sigma_theta;
  event.searched = start.searched;
  event.score = start.score;
  event.linear_window = start.searched ? start.window.linear_window : 0.0;
  event.ambiguity = start.ambiguity.norm();
}

/// A match's correction of the estimate, guess^-1 * match, heading wrapped.
Eigen::Vector3d Correction(const Pose2& guess, const Pose2& match) {
  Eigen::Vector3d r = guess.between(match).vector();
  r.z() = NormalizeAngle(r.z());
  return r;
}

void DescribeMatch(const IcpResult& best, const Pose2& guess, LoopCandidateEvent& event) {
  event.inlier_ratio = best.inlier_ratio;
  event.rmse = best.rmse;
  event.degenerate = best.degeneracy.degenerate;
  event.correction = Correction(guess, best.T_target_source);
}

}  // namespace

LoopCloser::LoopCloser(const PipelineConfig& config)
    : options_(config.loop_closure),
      icp_(config.loop_icp),
      match_noise_(config.match_noise),
      voxel_size_(config.local_map.voxel_size),
      submaps_(config.loop_closure, config.local_map.voxel_size,
               2 * static_cast<std::size_t>(std::max(config.loop_closure.max_candidates, 1))) {}

bool LoopCloser::Search(KeyframeGraph& graph, double log_start, PipelineObserver* observer) {
  const LoopClosureOptions& lc = options_;
  if (!lc.enabled || graph.size() < 2) return false;
  // The region around the newest keyframe, and with path_regions within it each keyframe's
  // own: smaller where a path of the graph ties the two more closely (PathRegions).
  const Eigen::Matrix3d& region = graph.search_covariance();
  if (lc.path_regions) regions_.Compute(graph.newest(), graph.chain_view(), graph.links(), region);
  const auto reach = [&](double sigma) {
    return std::min(lc.max_radius, lc.base_radius + lc.sigma_scale * sigma);
  };
  const double radius = reach(ScaledPositionSigma(region, 1.0));
  const std::function<double(std::size_t)> own_reach = [&](std::size_t k) {
    return reach(regions_.SigmaOf(k));
  };
  const std::vector<std::size_t> chosen =
      Candidates(graph, radius, lc.path_regions ? own_reach : nullptr);
  if (!lc.path_regions && !chosen.empty()) counts_.radii.push_back(static_cast<float>(radius));
  const std::vector<Eigen::Matrix3d> gate_covs = GateCovariances(graph, chosen);
  bool accepted = false;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (gate_covs[i] != graph.newest_covariance()) ++counts_.chain_gated;
    const Eigen::Matrix3d& own = lc.path_regions ? regions_.Of(chosen[i]) : region;
    const double sigma = ScaledPositionSigma(own, 1.0);
    const double sigma_theta = std::sqrt(std::max(0.0, own(2, 2)));
    if (lc.path_regions) counts_.radii.push_back(static_cast<float>(reach(sigma)));
    LoopCandidateEvent event;
    event.time = graph[graph.newest()].timestamp - log_start;
    event.candidate_time = graph[chosen[i]].timestamp - log_start;
    event.verdict = TryCandidate(graph, chosen[i], sigma, sigma_theta, gate_covs[i], event);
    accepted |= event.verdict == LoopVerdict::kAccepted;
    if (observer != nullptr) observer->OnLoopCandidate(event);
  }
  return accepted;
}

std::vector<std::size_t> LoopCloser::Candidates(
    const KeyframeGraph& graph, double radius,
    const std::function<double(std::size_t)>& reach) const {
  const LoopClosureOptions& lc = options_;
  const std::size_t cur = graph.newest();
  // One candidate per earlier traversal of this place, nearest first, skipping traversals a
  // closure tied to the graph within the last few keyframes.
  const std::size_t gap = TraversalGap(lc);
  const auto runs = NearestPerTraversal(graph, cur, radius, lc, reach);
  const std::vector<LoopClosure>& closures = graph.closures();
  std::vector<std::size_t> chosen;
  for (const auto& [d, k] : runs) {
    if (static_cast<int>(chosen.size()) >= lc.max_candidates) break;
    bool recently_closed = false;
    for (auto it = closures.rbegin(); it != closures.rend(); ++it) {
      const auto to = static_cast<std::size_t>(it->to.value),
                 from = static_cast<std::size_t>(it->from.value);
      if (cur - to > static_cast<std::size_t>(lc.skip_after_closure)) break;
      if ((from > k ? from - k : k - from) <= gap) recently_closed = true;
    }
    if (!recently_closed) chosen.push_back(k);
  }
  return chosen;
}

std::vector<Eigen::Matrix3d> LoopCloser::GateCovariances(
    const KeyframeGraph& graph, const std::vector<std::size_t>& chosen) const {
  if (!options_.chain_gate) {
    return std::vector<Eigen::Matrix3d>(chosen.size(), graph.newest_covariance());
  }
  return ChainGateCovariances(
      graph.newest(), [&](std::size_t k) { return graph.pose(k); },
      [&](std::size_t k) { return graph[k].edge_cov; }, graph.newest_covariance(), chosen);
}

LoopVerdict LoopCloser::TryCandidate(KeyframeGraph& graph, std::size_t c, double sigma_xy,
                                     double sigma_theta, const Eigen::Matrix3d& gate_cov,
                                     LoopCandidateEvent& event) {
  const LoopClosureOptions& lc = options_;
  const std::size_t cur = graph.newest();
  const Pose2 T_cur = graph.pose(cur);
  const Pose2 guess = graph.pose(c).between(T_cur);
  const PointCloud2& points = graph[cur].points;
  // The candidate's submap reaches further (SubmapExtent) for a pass seen the other way round
  // (reverse_submap_back: the current scan looks where that pass came from) and, with
  // submap_window_reach, as far along its pass as the window reaches (the traversal's keyframe
  // nearest the estimate can lie that far from the place).
  const double window = LinearWindow(sigma_xy, sigma_theta, lc);
  const SubmapExtent extent{lc.reverse_submap_back > 0 && ReversePass(guess),
                            std::min(lc.submap_window_reach * window, lc.submap_radius)};
  CandidateTarget& target = submaps_.Get(graph, c, extent);
  ++counts_.candidates;
  const IcpStart start = FindIcpStart(points, target, guess, window, sigma_theta, lc);
  Describe(start, cur, c, sigma_xy, sigma_theta, event);
  if (start.searched) counts_.linear_windows.push_back(static_cast<float>(event.linear_window));
  if (!start.found) {
    ++counts_.rejected_icp;
    return LoopVerdict::kRejectedCorrelative;
  }
  const IcpResult best = Align(points, target.tree(), start.pose, icp_);
  DescribeMatch(best, guess, event);
  if (!GoodLoopMatch(best, lc)) {
    ++counts_.rejected_icp;
    return LoopVerdict::kRejectedIcp;
  }
  // A degenerate match (a corridor seen from inside) fixes nothing along the corridor's
  // axis, and ICP slides there to wherever the submap ends; an ambiguous one (the scan also
  // fits elsewhere, e.g. one door along a corridor) may have picked the wrong of two
  // placements. Either keeps only what it observes: the estimate's value and no information
  // along that direction (`unobserved`, in the current keyframe's frame).
  Pose2 measured = best.T_target_source;
  Eigen::Matrix3d meas_cov = MatchCovariance(best.information, match_noise_);
  const bool ambiguous = !best.degeneracy.degenerate && start.ambiguity.norm() > 0.0;
  Eigen::Vector2d unobserved = Eigen::Vector2d::Zero();
  if (best.degeneracy.degenerate || ambiguous) {
    if (!lc.accept_degenerate) {
      ++counts_.rejected_degenerate;
      return LoopVerdict::kRejectedDegenerate;
    }
    unobserved = best.degeneracy.degenerate
                     ? best.degeneracy.weakest_translation.normalized()
                     : (measured.rotation().transpose() * start.ambiguity).normalized();
    KeepObserved(guess, unobserved, measured, meas_cov);
  }
  event.correction = Correction(guess, measured);
  // An ambiguous match that corrects the estimate by half its alias period or more is
  // likelier one of the repeats of what it aliases with (the building world's identical
  // rooms) than the truth.
  if (BeyondHalfAliasPeriod(guess, measured, start.ambiguity)) {
    ++counts_.rejected_alias;
    return LoopVerdict::kRejectedAlias;
  }
  // The correlative search looked for the closure within its window and no farther: a match
  // that ICP carries out of it (what it observes of it: the unobserved direction is the
  // estimate's) had its best fit at the window's edge, so the real optimum was never compared
  // with it. On ACES these are a corridor's door period away from the true placement.
  if (start.searched && !InsideSearchWindow(guess, measured, start.window.linear_window,
                                            start.window.angular_window)) {
    ++counts_.rejected_outside_window;
    return LoopVerdict::kRejectedOutsideWindow;
  }
  // Consistency with the graph: the measured relative pose against the current estimate,
  // with the current pose's uncertainty relative to the candidate and the match's, in the
  // current keyframe's frame.
  event.chi2 = LoopClosureChi2(guess, measured, T_cur, gate_cov, lc.uncertainty_scale, meas_cov);
  if (!(event.chi2 <= lc.chi2_gate)) {
    ++counts_.rejected_gate;
    return LoopVerdict::kRejectedGate;
  }
  // A full closure that free space contradicts. A partial one is not checked: along the
  // direction it does not observe it keeps the estimate, and with it the estimate's drift,
  // whose contradictions say nothing of the match (checked where its match placed the scan,
  // or at its least contradicted placement along that direction, partial closures that hold
  // the graph together are lost: 11 and 36 incorrect closures on bench/pipeline/worlds.sh's
  // 20 worlds instead of 1).
  const bool full = unobserved.squaredNorm() == 0.0;
  if (full) {
    event.free_space_conflict = FreeSpaceConflict(graph, c, cur, measured, lc, extent);
  }
  if (event.free_space_conflict > lc.max_free_space_conflict) {
    ++counts_.rejected_free_space;
    return LoopVerdict::kRejectedFreeSpace;
  }
  // Last, as the dearest check: a wide search, a large correction or a full closure to a pass
  // seen the other way round, confirmed by the recent keyframes' context. A narrow search
  // seldom corrects the estimate by more than half a metre; when it does, a look-alike a metre
  // off can score nearly as well as the right placement (world 19 of bench/pipeline/worlds.sh:
  // its only wrong closure, a partial match 1.3 m off). A reverse pass's longer submap lets a
  // scan slide along a corridor to such a look-alike (world 16: 1.1 m off, a full match
  // correcting the estimate by 0.49 m). A partial one keeps the estimate along the corridor,
  // where a featureless corridor's context is ambiguous too (the shipped corridor world).
  const bool wide = start.window.linear_window > lc.context_window;
  const bool large = event.correction.head<2>().norm() > lc.context_correction;
  if (start.searched && lc.context_window > 0.0 && (wide || large || (extent.reverse && full)) &&
      !ContextAgrees(graph, c, guess, measured, unobserved, start.window)) {
    ++counts_.rejected_context;
    return LoopVerdict::kRejectedContext;
  }
  graph.AddLoopClosure(LoopEdge(graph, c, cur, measured, meas_cov),
                       {graph[c].id, graph[cur].id, best.inlier_ratio, best.rmse, event.chi2});
  CountAccepted(guess, measured, best.degeneracy.degenerate, ambiguous);
  return LoopVerdict::kAccepted;
}

void LoopCloser::CountAccepted(const Pose2& guess, const Pose2& measured, bool degenerate,
                               bool ambiguous) {
  ++counts_.accepted;
  // Out of reach of a fixed 8 m radius and 3 m window.
  if (guess.translation().norm() > 8.0 || guess.between(measured).translation().norm() > 3.0) {
    ++counts_.beyond_fixed_caps;
  }
  if (degenerate) ++counts_.degenerate_partial;
  if (ambiguous) ++counts_.ambiguous_partial;
}

bool LoopCloser::ContextAgrees(const KeyframeGraph& graph, std::size_t c, const Pose2& guess,
                               const Pose2& measured, const Eigen::Vector2d& unobserved,
                               const CorrelativeOptions& window) const {
  const LoopClosureOptions& lc = options_;
  const std::size_t cur = graph.newest();
  // The recent keyframes: the last context_path metres of path.
  const double recent_from = graph[cur].path_distance - lc.context_path;
  // Neither reaches across the start of this run (a resumed session's keyframes lie elsewhere).
  const std::size_t run = graph.first_of_run();
  std::size_t first = cur;
  while (first > run && graph[first - 1].path_distance >= recent_from) --first;
  // The candidate's surroundings, short of the recent keyframes.
  const double around = graph[c].path_distance;
  const std::size_t c_first = c >= run ? run : 0, c_end = c >= run ? first : std::min(first, run);
  std::size_t lo = c, hi = c;
  while (lo > c_first && graph[lo - 1].path_distance >= around - lc.context_path) --lo;
  while (hi + 1 < c_end && graph[hi + 1].path_distance <= around + lc.context_path) ++hi;
  const PointCloud2 query =
      graph.Merge(first, cur, graph.pose(cur).inverse(), lc.context_radius, 2.0 * voxel_size_);
  const PointCloud2 target = graph.Merge(lo, hi, graph.pose(c).inverse(),
                                         lc.context_radius + window.linear_window, voxel_size_);
  const CorrelativeResult cr =
      MatchCorrelative(query, BuildLikelihoodGrid(target, lc.grid), guess, window);
  if (!cr.found || cr.ambiguous) return false;
  const Pose2 d = measured.between(cr.T_target_source);  // in the current keyframe's frame
  Eigen::Vector2d t = d.translation();
  if (unobserved.squaredNorm() > 0.0) t -= t.dot(unobserved) * unobserved;
  return t.norm() <= lc.context_agreement &&
         std::abs(NormalizeAngle(d.theta())) <= lc.context_agreement_theta;
}

}  // namespace slam2d::pipeline
