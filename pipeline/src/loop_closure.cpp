// SPDX-License-Identifier: MIT
// Loop closures: candidate search around the current pose, verification (correlative search
// then ICP, chi2 gate), re-optimisation, and the dense refinement after the online pass.
#include <cstdio>
#include <unordered_set>

#include "slam2d/frontend/correlative_matcher.h"
#include "slam_pipeline_impl.h"

namespace slam2d {

using pipeline::Clock;
using pipeline::Seconds;
using pipeline::UsableMatch;

PointCloud2 SlamPipeline::Impl::Submap(std::size_t center) const {
  const std::size_t w = static_cast<std::size_t>(config.loop_closure.submap_half_width);
  const std::size_t lo = center > w ? center - w : 0;
  const std::size_t hi = std::min(keyframes.size() - 1, center + w);
  return MergeKeyframes(lo, hi, KeyframePose(center).inverse(), config.loop_closure.submap_radius);
}

bool SlamPipeline::Impl::TryLoopClosure(std::size_t c, double sigma_xy, double sigma_theta,
                                        const Eigen::Matrix3d& gate_cov) {
  const LoopClosureOptions& lc = config.loop_closure;
  const std::size_t cur = keyframes.size() - 1;
  const Pose2 T_c = KeyframePose(c), T_cur = KeyframePose(cur);
  const Pose2 guess = T_c.between(T_cur);
  PointCloud2 submap = Submap(c);
  ++stats.loop_candidates;
  auto reject_debug = [&](const char* why, const Pose2& at, double rmse) {
    const Eigen::Vector3d r = guess.between(at).vector();
    std::fprintf(stderr, "reject %s t=%.1f cur=%zu cand=%zu r=[%.3f %.3f %.3f] rmse=%.3f\n", why,
                 stats.last_timestamp - stats.first_timestamp, cur, c, r.x(), r.y(),
                 NormalizeAngle(r.z()), rmse);
  };

  Pose2 start = guess;
  double score = 1.0;
  Eigen::Vector2d ambiguity = Eigen::Vector2d::Zero();  // best to second peak, candidate frame
  const bool search = sigma_xy > lc.icp_only_sigma || sigma_theta > lc.icp_only_sigma_theta;
  CorrelativeOptions co;
  if (search) {
    co.linear_window =
        std::clamp(lc.window_sigmas * sigma_xy, lc.min_linear_window, lc.max_linear_window);
    co.angular_window =
        std::clamp(lc.window_sigmas * sigma_theta, lc.min_angular_window, lc.max_angular_window);
    co.min_score = lc.min_correlative_score;
    co.ambiguity_distance = lc.ambiguity_distance;
    co.ambiguity_ratio = lc.ambiguity_ratio;
    const LikelihoodGrid grid = BuildLikelihoodGrid(submap, lc.grid);
    const CorrelativeResult cr = MatchCorrelative(keyframes[cur].points, grid, guess, co);
    if (!cr.found) {
      if (debug) reject_debug("correlative", guess, 0.0);
      ++stats.loop_rejected_icp;
      return false;
    }
    start = cr.T_target_source;
    score = cr.score;
    if (cr.ambiguous) ambiguity = cr.second.translation() - cr.T_target_source.translation();
  }
  const KdTree2 target(std::move(submap));
  const IcpResult best = Align(keyframes[cur].points, target, start, config.loop_icp);
  if (!UsableMatch(best) || best.inlier_ratio < lc.min_inlier_ratio || best.rmse > lc.max_rmse) {
    if (debug) reject_debug("icp", best.T_target_source, best.rmse);
    ++stats.loop_rejected_icp;
    return false;
  }
  // A degenerate match (a corridor seen from inside) fixes nothing along the corridor's
  // axis, and ICP slides there to wherever the submap ends; an ambiguous one (the scan also
  // fits elsewhere, e.g. one door along a corridor) may have picked the wrong of two
  // placements. Either keeps only what it observes: the estimate's value and no information
  // along that direction (`unobserved`, in the current keyframe's frame).
  Pose2 measured = best.T_target_source;
  Eigen::Matrix3d meas_cov = pipeline::MatchCovariance(best.information, config.match_noise);
  const bool ambiguous = !best.degeneracy.degenerate && ambiguity.norm() > 0.0;
  if (best.degeneracy.degenerate || ambiguous) {
    if (!lc.accept_degenerate) {
      ++stats.loop_rejected_degenerate;
      return false;
    }
    const Eigen::Vector2d unobserved =
        best.degeneracy.degenerate ? best.degeneracy.weakest_translation.normalized()
                                   : (measured.rotation().transpose() * ambiguity).normalized();
    pipeline::KeepObserved(guess, unobserved, measured, meas_cov);
  }
  // An ambiguous match that corrects the estimate by half its alias period or more is
  // likelier one of the repeats of what it aliases with (the building world's identical
  // rooms) than the truth.
  if (pipeline::BeyondHalfAliasPeriod(guess, measured, ambiguity)) {
    if (debug) reject_debug("alias", measured, best.rmse);
    ++stats.loop_rejected_alias;
    return false;
  }
  // The correlative search looked for the closure within its window (window_sigmas of the
  // uncertainty, clamped) and no farther: a match that ICP carries out of it (what it observes
  // of it: the unobserved direction is the estimate's) had its best fit at the window's edge,
  // so the real optimum was never compared with it. On ACES these are a corridor's door
  // period away from the true placement, with chi2 inside the gate.
  if (search &&
      !pipeline::InsideSearchWindow(guess, measured, co.linear_window, co.angular_window)) {
    if (debug) reject_debug("outside window", measured, best.rmse);
    ++stats.loop_rejected_outside_window;
    return false;
  }
  // Consistency with the graph: the measured relative pose against the current estimate,
  // with the current pose's uncertainty relative to the candidate and the match's, in the
  // current keyframe's frame.
  const double chi2 =
      pipeline::LoopClosureChi2(guess, measured, T_cur, gate_cov, lc.uncertainty_scale, meas_cov);
  if (debug) {
    const Eigen::Vector3d r = guess.between(measured).vector();  // as LoopClosureChi2's
    std::fprintf(stderr,
                 "loop t=%.1f/%.1f cur=%zu cand=%zu sxy=%.3f sth=%.3f search=%d score=%.2f "
                 "r=[%.3f %.3f %.3f] inl=%.2f rmse=%.3f chi2=%.1f win=%.2f amb=%.2f deg=%d\n",
                 stats.last_timestamp - stats.first_timestamp,
                 scans[keyframes[c].scan_index].timestamp - stats.first_timestamp, cur, c, sigma_xy,
                 sigma_theta, search, score, r.x(), r.y(), NormalizeAngle(r.z()),
                 best.inlier_ratio, best.rmse, chi2, search ? co.linear_window : 0.0,
                 ambiguity.norm(), static_cast<int>(best.degeneracy.degenerate));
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
  if (ambiguous) ++stats.loop_ambiguous_partial;
  return true;
}

void SlamPipeline::Impl::SearchLoopClosures() {
  const LoopClosureOptions& lc = config.loop_closure;
  if (!lc.enabled || keyframes.size() < 2) return;
  const auto t0 = Clock::now();
  const std::size_t cur = keyframes.size() - 1;
  const Pose2 T_cur = KeyframePose(cur);
  const double sigma = pipeline::ScaledPositionSigma(cov_last_keyframe, lc.uncertainty_scale);
  const double sigma_theta =
      std::sqrt(lc.uncertainty_scale * std::max(0.0, cov_last_keyframe(2, 2)));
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
      const auto to = static_cast<std::size_t>(it->to.value),
                 from = static_cast<std::size_t>(it->from.value);
      if (cur - to > static_cast<std::size_t>(lc.skip_after_closure)) break;
      if ((from > k ? from - k : k - from) <= gap) recently_closed = true;
    }
    if (!recently_closed) chosen.push_back(k);
  }
  const std::vector<Eigen::Matrix3d> gate_covs = GateCovariances(chosen);
  bool accepted = false;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (gate_covs[i] != cov_last_keyframe) ++stats.loop_chain_gated;
    accepted |= TryLoopClosure(chosen[i], sigma, sigma_theta, gate_covs[i]);
  }
  stats.loop_search_s += Seconds(t0);
  if (accepted) Reoptimize();
}

std::vector<Eigen::Matrix3d> SlamPipeline::Impl::GateCovariances(
    const std::vector<std::size_t>& chosen) const {
  if (!config.loop_closure.chain_gate) {
    return std::vector<Eigen::Matrix3d>(chosen.size(), cov_last_keyframe);
  }
  return pipeline::ChainGateCovariances(
      keyframes.size() - 1, [&](std::size_t k) { return KeyframePose(k); },
      [&](std::size_t k) { return keyframes[k].edge_cov; }, cov_last_keyframe, chosen);
}

void SlamPipeline::Impl::Reoptimize() {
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

std::size_t SlamPipeline::Impl::RefineClosures() {
  const LoopClosureOptions& lc = config.loop_closure;
  std::size_t added = 0;
  std::unordered_set<std::uint64_t> linked;
  auto key = [](std::size_t a, std::size_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (const Edge& e : optimizer.graph().edges()) {
    linked.insert(
        key(static_cast<std::size_t>(e.from.value), static_cast<std::size_t>(e.to.value)));
  }
  const std::size_t gap = 2 * static_cast<std::size_t>(lc.submap_half_width) + 1;
  std::vector<Edge> new_edges;
  for (std::size_t cur = 1; cur < keyframes.size();
       cur += static_cast<std::size_t>(lc.refine_stride)) {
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
      Eigen::Matrix3d cov = pipeline::MatchCovariance(r.information, config.match_noise);
      // As online: a degenerate match keeps the estimate along the axis it does not observe.
      if (r.degeneracy.degenerate) {
        pipeline::KeepObserved(guess, r.degeneracy.weakest_translation.normalized(), e.measurement,
                               cov);
        ++stats.refined_degenerate_partial;
      }
      e.information = pipeline::SafeInverse(cov);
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

}  // namespace slam2d
