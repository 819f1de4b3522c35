// SPDX-License-Identifier: MIT
#include "slam2d/eval/trajectory_errors.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "slam2d/core/error.h"
#include "slam2d/eval/alignment.h"

namespace slam2d {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string StampRange(const Trajectory& t) {
  if (t.empty()) return "no poses";
  auto [lo, hi] = std::minmax_element(
      t.begin(), t.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.timestamp < b.timestamp; });
  std::ostringstream os;
  os.precision(17);
  os << t.size() << " poses, stamps [" << lo->timestamp << ", " << hi->timestamp << "]";
  return os.str();
}

std::vector<PoseAssociation> AssociateOrThrow(const Trajectory& est, const Trajectory& gt,
                                              double max_dt_s) {
  auto pairs = AssociateByTimestamp(est, gt, max_dt_s);
  if (pairs.size() < 2) {
    std::ostringstream os;
    os << "only " << pairs.size() << " pose(s) of the estimate (" << StampRange(est)
       << ") match a ground-truth stamp (" << StampRange(gt) << ") within " << max_dt_s
       << " s; are these trajectories of the same run?";
    throw Error(os.str());
  }
  return pairs;
}

}  // namespace

std::vector<PoseAssociation> AssociateByTimestamp(const Trajectory& estimate,
                                                  const Trajectory& ground_truth, double max_dt_s) {
  const bool est_shorter = estimate.size() <= ground_truth.size();
  const Trajectory& shorter = est_shorter ? estimate : ground_truth;
  const Trajectory& longer = est_shorter ? ground_truth : estimate;
  std::vector<std::size_t> order(longer.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return longer[a].timestamp < longer[b].timestamp;
  });
  std::vector<PoseAssociation> pairs;
  for (std::size_t i = 0; i < shorter.size() && !order.empty(); ++i) {
    const double t = shorter[i].timestamp;
    auto it = std::lower_bound(order.begin(), order.end(), t,
                               [&](std::size_t k, double s) { return longer[k].timestamp < s; });
    std::size_t best = order.size();  // position in `order`
    double best_dt = max_dt_s;
    for (auto c : {it, it == order.begin() ? order.end() : it - 1}) {
      if (c == order.end()) continue;
      const double dt = std::abs(longer[*c].timestamp - t);
      if (dt <= best_dt) {
        // Ties prefer the earlier candidate (checked second) as numpy's argmin does.
        best_dt = dt;
        best = static_cast<std::size_t>(c - order.begin());
      }
    }
    if (best == order.size()) continue;
    const std::size_t j = order[best];
    pairs.push_back(est_shorter ? PoseAssociation{i, j} : PoseAssociation{j, i});
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const PoseAssociation& a, const PoseAssociation& b) {
                     return a.ground_truth < b.ground_truth;
                   });
  return pairs;
}

AteResult ComputeAte(const Trajectory& estimate, const Trajectory& ground_truth,
                     const AteOptions& options) {
  AteResult r;
  r.estimate_poses = estimate.size();
  r.ground_truth_poses = ground_truth.size();
  r.pairs = AssociateOrThrow(estimate, ground_truth, options.max_dt_s);
  if (options.align) {
    std::vector<Eigen::Vector2d> src, ref;
    for (const PoseAssociation& p : r.pairs) {
      src.push_back(estimate[p.estimate].pose.translation());
      ref.push_back(ground_truth[p.ground_truth].pose.translation());
    }
    r.T_gt_est = AlignRigid2D(src, ref);
  }
  for (const PoseAssociation& p : r.pairs) {
    const Pose2 P = r.T_gt_est * estimate[p.estimate].pose;
    const Pose2& Q = ground_truth[p.ground_truth].pose;
    r.translation_m.push_back((P.translation() - Q.translation()).norm());
    r.rotation_deg.push_back(std::abs(Q.between(P).theta()) * kRadToDeg);
  }
  r.translation = ComputeErrorStatistics(r.translation_m);
  r.rotation = ComputeErrorStatistics(r.rotation_deg);
  return r;
}

RpeResult ComputeRpe(const Trajectory& estimate, const Trajectory& ground_truth,
                     const RpeOptions& options) {
  if (!(options.delta > 0.0) || !std::isfinite(options.delta)) {
    throw Error("RPE delta must be positive and finite");
  }
  if (options.unit == DeltaUnit::kFrames && options.delta != std::floor(options.delta)) {
    throw Error("RPE delta in frames must be an integer");
  }
  RpeResult r;
  r.pairs = AssociateOrThrow(estimate, ground_truth, options.max_dt_s);
  const auto& pairs = r.pairs;
  const std::size_t n = pairs.size();
  auto P = [&](std::size_t k) -> const Pose2& { return estimate[pairs[k].estimate].pose; };
  auto Q = [&](std::size_t k) -> const Pose2& { return ground_truth[pairs[k].ground_truth].pose; };

  if (options.unit == DeltaUnit::kFrames) {
    const auto d = static_cast<std::size_t>(options.delta);
    if (options.all_pairs) {
      for (std::size_t i = 0; i + d < n; ++i) r.index_pairs.emplace_back(i, i + d);
    } else {
      for (std::size_t i = 0; i + d < n; i += d) r.index_pairs.emplace_back(i, i + d);
    }
  } else {
    std::vector<double> path(n, 0.0);  // ground-truth path length up to each index
    for (std::size_t k = 1; k < n; ++k)
      path[k] = path[k - 1] + (Q(k).translation() - Q(k - 1).translation()).norm();
    if (options.all_pairs) {
      for (std::size_t i = 0; i + 1 < n; ++i) {
        // path is non-decreasing: the closest is next to the first j with path >= target.
        const double target = path[i] + options.delta;
        const auto it =
            std::lower_bound(path.begin() + static_cast<std::ptrdiff_t>(i) + 1, path.end(), target);
        std::size_t best = it == path.end() ? n - 1 : static_cast<std::size_t>(it - path.begin());
        if (best > i + 1 && std::abs(path[best - 1] - target) <= std::abs(path[best] - target))
          --best;
        // Equal path lengths (standing still): evo's argmin takes the first of them.
        while (best > i + 1 && path[best - 1] == path[best]) --best;
        if (std::abs(path[best] - path[i] - options.delta) <=
            options.relative_delta_tolerance * options.delta)
          r.index_pairs.emplace_back(i, best);
      }
    } else {
      std::vector<std::size_t> ids;
      double since = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (k > 0) since += path[k] - path[k - 1];
        if (since >= options.delta) {
          ids.push_back(k);
          since = 0.0;
        }
      }
      for (std::size_t k = 0; k + 1 < ids.size(); ++k)
        r.index_pairs.emplace_back(ids[k], ids[k + 1]);
    }
  }
  for (const auto& [i, j] : r.index_pairs) {
    const Pose2 E = Q(i).between(Q(j)).inverse() * P(i).between(P(j));
    r.translation_m.push_back(E.translation().norm());
    r.rotation_deg.push_back(std::abs(E.theta()) * kRadToDeg);
  }
  r.translation = ComputeErrorStatistics(r.translation_m);
  r.rotation = ComputeErrorStatistics(r.rotation_deg);
  return r;
}

}  // namespace slam2d
