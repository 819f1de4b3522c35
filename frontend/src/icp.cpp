// SPDX-License-Identifier: MIT
#include "slam2d/frontend/icp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <ostream>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {

const char* ToString(IcpStatus status) {
  switch (status) {
    case IcpStatus::kConverged:
      return "converged";
    case IcpStatus::kMaxIterations:
      return "max_iterations";
    case IcpStatus::kLowOverlap:
      return "low_overlap";
    case IcpStatus::kTooFewPoints:
      return "too_few_points";
    case IcpStatus::kTooFewCorrespondences:
      return "too_few_correspondences";
    case IcpStatus::kInvalidGuess:
      return "invalid_guess";
  }
  return "unknown";
}

std::ostream& operator<<(std::ostream& os, const IcpResult& r) {
  os << "IcpResult{" << ToString(r.status) << " T_target_source=" << r.T_target_source
     << " iterations=" << r.iterations << " inliers=" << r.inliers << " ratio=" << r.inlier_ratio
     << " rmse=" << r.rmse;
  if (!r.message.empty()) os << " message=\"" << r.message << '"';
  return os << '}';
}

std::vector<Correspondence> FindCorrespondences(const PointCloud2& source, const KdTree2& target,
                                                const Pose2& T_target_source, double max_distance) {
  const Eigen::Matrix2d R = T_target_source.rotation();
  const Eigen::Vector2d t = T_target_source.translation();
  std::vector<Correspondence> pairs;
  pairs.reserve(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (const auto hit = target.Nearest(R * source[i] + t, max_distance)) {
      pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(hit->index),
                       hit->distance_sq});
    }
  }
  return pairs;
}

CorrespondenceSearch::CorrespondenceSearch(const PointCloud2& source, const KdTree2& target)
    : source_(&source), target_(&target), cache_(source.size()) {}

bool CorrespondenceSearch::Serves(const PointCloud2& source, const KdTree2& target) const {
  return source_ == &source && target_ == &target;
}

void CorrespondenceSearch::KeepOnly(const PointCloud2& kept,
                                    std::span<const std::uint8_t> dropped) {
  if (dropped.size() != cache_.size()) {
    throw Error("CorrespondenceSearch::KeepOnly: one flag per point of the old source");
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < cache_.size(); ++i) {
    if (!dropped[i]) cache_[n++] = cache_[i];
  }
  if (n != kept.size()) {
    throw Error("CorrespondenceSearch::KeepOnly: not as many kept points as unflagged ones");
  }
  cache_.resize(n);
  source_ = &kept;
}

CorrespondenceSearch& CorrespondenceSearch::SharedOrOwn(CorrespondenceSearch* shared,
                                                        std::optional<CorrespondenceSearch>& own,
                                                        const PointCloud2& source,
                                                        const KdTree2& target) {
  if (shared != nullptr && shared->Serves(source, target)) return *shared;
  return own.emplace(source, target);
}

std::vector<Correspondence> CorrespondenceSearch::Find(const Pose2& T_target_source,
                                                       double max_distance) {
  const Eigen::Matrix2d R = T_target_source.rotation();
  const Eigen::Vector2d t = T_target_source.translation();
  std::vector<Correspondence> pairs;
  pairs.reserve(source_->size());
  const PointCloud2& targets = target_->points();
  const double gate_sq = max_distance * max_distance;
  const auto distance_sq = [&](const Eigen::Vector2d& q, std::uint32_t j) {
    const Eigen::Vector2d diff = q - targets[j];
    return diff.x() * diff.x() + diff.y() * diff.y();
  };
  for (std::size_t i = 0; i < source_->size(); ++i) {
    const Eigen::Vector2d q = R * (*source_)[i] + t;
    Entry& e = cache_[i];
    // No target point but the kept ones lies closer than `limit` to q; a hair is taken off
    // for the rounding of the distances compared (NaN before the first search: no reuse).
    const double limit = (e.reach - (q - e.query).norm()) * (1.0 - 1e-12) - 1e-12;
    std::uint32_t nearest = 0;
    double nearest_sq = std::numeric_limits<double>::infinity();
    for (std::uint32_t k = 0; k < e.count; ++k) {
      const double d = distance_sq(q, e.kept[k]);
      if (d < nearest_sq) {
        nearest_sq = d;
        nearest = e.kept[k];
      }
    }
    const bool known = limit > 0.0 && nearest_sq < limit * limit;
    if (!known) {
      if (limit >= max_distance) continue;  // nothing within the gate
      std::array<Neighbor, kKept> hits;
      const std::size_t n = target_->Knn(q, std::span<Neighbor>(hits), max_distance);
      ++searches_;
      e.query = q;
      e.count = static_cast<std::uint32_t>(n);
      for (std::size_t k = 0; k < n; ++k) e.kept[k] = static_cast<std::uint32_t>(hits[k].index);
      // Nothing else lies closer than the farthest kept point, or than the gate when fewer
      // than kKept lay within it.
      e.reach = n == kKept ? std::sqrt(hits[kKept - 1].distance_sq) : max_distance;
      if (n == 0) continue;
      nearest = e.kept[0];
      nearest_sq = distance_sq(q, nearest);
    }
    if (nearest_sq < gate_sq) pairs.push_back({static_cast<std::uint32_t>(i), nearest, nearest_sq});
  }
  return pairs;
}

std::vector<Correspondence> TrimCorrespondences(std::vector<Correspondence> pairs,
                                                double fraction) {
  if (fraction >= 1.0 || pairs.empty()) return pairs;
  const auto keep = static_cast<std::size_t>(
      std::ceil(std::max(0.0, fraction) * static_cast<double>(pairs.size())));
  if (keep == 0) return {};
  std::nth_element(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                   pairs.end(), [](const Correspondence& a, const Correspondence& b) {
                     return a.distance_sq < b.distance_sq;
                   });
  pairs.resize(keep);
  return pairs;
}

double KernelWeight(IcpKernel kernel, double scale, double r) {
  switch (kernel) {
    case IcpKernel::kNone:
      return 1.0;
    case IcpKernel::kHuber:
      return r <= scale ? 1.0 : scale / r;
    case IcpKernel::kCauchy:
      return 1.0 / (1.0 + (r / scale) * (r / scale));
  }
  return 1.0;
}

PairMoments AccumulatePairs(const PointCloud2& source, const PointCloud2& target,
                            const Pose2& T_target_source, const std::vector<Correspondence>& pairs,
                            IcpKernel kernel, double kernel_scale) {
  const Eigen::Matrix2d R = T_target_source.rotation();
  const Eigen::Vector2d t = T_target_source.translation();
  PairMoments m;
  Eigen::Vector2d sum_q = Eigen::Vector2d::Zero(), sum_y = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_qy = Eigen::Matrix2d::Zero();
  for (const Correspondence& c : pairs) {
    const Eigen::Vector2d q = R * source[c.source] + t;
    const Eigen::Vector2d& y = target[c.target];
    const double w = KernelWeight(kernel, kernel_scale, std::sqrt(c.distance_sq));
    m.weight += w;
    sum_q += w * q;
    sum_y += w * y;
    sum_qy += w * q * y.transpose();
  }
  if (m.weight <= 0.0) return m;
  m.mean_source = sum_q / m.weight;
  m.mean_target = sum_y / m.weight;
  // sum w (q - mq)(y - my)^T = sum w q y^T - W mq my^T
  m.cross = sum_qy - m.weight * m.mean_source * m.mean_target.transpose();
  return m;
}

Pose2 SolveRigid(const PairMoments& m) {
  if (m.weight <= 0.0) return Pose2::Identity();
  const Eigen::Matrix2d& C = m.cross;
  const double theta = std::atan2(C(0, 1) - C(1, 0), C(0, 0) + C(1, 1));
  const Pose2 rotation(0.0, 0.0, theta);
  return {m.mean_target - rotation.rotation() * m.mean_source, theta};
}

namespace {

bool ValidOptions(const IcpOptions& o) {
  return o.max_iterations > 0 && o.max_correspondence_distance > 0.0 &&
         std::isfinite(o.max_correspondence_distance) && o.min_correspondence_distance > 0.0 &&
         o.trim_fraction > 0.0 && (o.kernel == IcpKernel::kNone || o.kernel_scale > 0.0);
}

IcpResult Fail(IcpResult r, IcpStatus status, std::string message) {
  r.status = status;
  r.converged = false;
  r.message = std::move(message);
  return r;
}

// The match's pose, inliers, RMSE, information and degeneracy at T, from its pairs there.
void Score(const PointCloud2& source, const KdTree2& target, const Pose2& T,
           const std::vector<Correspondence>& pairs, const IcpOptions& options,
           TargetNormals& normals, IcpResult& result) {
  result.T_target_source = T;
  result.inliers = pairs.size();
  result.inlier_ratio = static_cast<double>(pairs.size()) / static_cast<double>(source.size());
  const Eigen::Matrix2d R = T.rotation();
  const Eigen::Vector2d t = T.translation();
  double sum_sq = 0.0;
  for (const Correspondence& c : pairs)
    sum_sq += (R * source[c.source] + t - target.points()[c.target]).squaredNorm();
  result.rmse = std::sqrt(sum_sq / static_cast<double>(pairs.size()));
  result.information = PointToLineInformation(source, target, T, pairs, options, normals);
  result.degeneracy = AnalyzeDegeneracy(result.information, options.degeneracy_ratio);
}

}  // namespace

IcpResult PolishAgain(const PointCloud2& source, const KdTree2& target, const IcpResult& match,
                      double point_to_point_weight, const IcpOptions& options,
                      TargetNormals* shared_normals, CorrespondenceSearch* shared_search) {
  if (!match.converged || options.point_to_line_iterations <= 0) return match;
  std::optional<TargetNormals> own_normals;
  TargetNormals& normals = TargetNormals::SharedOrOwn(shared_normals, own_normals, target, options);
  IcpOptions o = options;
  o.point_to_point_weight = point_to_point_weight;
  std::optional<CorrespondenceSearch> own_search;
  CorrespondenceSearch& search =
      CorrespondenceSearch::SharedOrOwn(shared_search, own_search, source, target);
  const Pose2 T = RefinePointToLine(source, target, match.T_target_source, match.final_gate,
                                    o.point_to_line_iterations, o, &normals, &search);
  const std::vector<Correspondence> pairs =
      TrimCorrespondences(search.Find(T, match.final_gate), options.trim_fraction);
  if (pairs.size() < std::max<std::size_t>(options.min_correspondences, 3)) return match;
  IcpResult result = match;
  Score(source, target, T, pairs, options, normals, result);
  return result;
}

namespace {

/// Why the inputs cannot be aligned, as a failed result, if they cannot.
std::optional<IcpResult> InputProblem(const PointCloud2& source, const KdTree2& target,
                                      const IcpOptions& options, const IcpResult& result) {
  if (!result.T_target_source.vector().allFinite()) {
    return Fail(result, IcpStatus::kInvalidGuess, "initial guess is not finite");
  }
  if (!ValidOptions(options)) {
    return Fail(result, IcpStatus::kInvalidGuess,
                "invalid ICP options (non-positive gate, iterations or kernel scale)");
  }
  const std::size_t min_points = std::max<std::size_t>(options.min_points, 3);
  if (source.size() < min_points || target.size() < min_points) {
    return Fail(result, IcpStatus::kTooFewPoints,
                "too few points: source " + std::to_string(source.size()) + ", target " +
                    std::to_string(target.size()) + " (need " + std::to_string(min_points) + ")");
  }
  for (const Eigen::Vector2d& p : source) {
    if (!p.allFinite())
      return Fail(result, IcpStatus::kTooFewPoints, "source has a non-finite point");
  }
  return std::nullopt;
}

/// Where the point-to-point iterations ended.
struct PointToPointRun {
  Pose2 T;
  std::vector<Correspondence> pairs;  ///< of the last iteration, at its gate
  int iterations = 0;
  double final_gate = 0.0;  ///< gate of the last iteration that had enough pairs
  bool converged = false;
  std::string failure;  ///< non-empty: an iteration had too few pairs
};

/// Point-to-point iterations from `guess` with a gate that shrinks with the inlier RMSE,
/// until the step or the relative change of the MSE is small.
PointToPointRun IteratePointToPoint(const PointCloud2& source, const KdTree2& target,
                                    const Pose2& guess, const IcpOptions& options,
                                    CorrespondenceSearch& search, std::size_t min_pairs) {
  PointToPointRun run;
  run.T = guess;
  double gate = options.max_correspondence_distance;
  double previous_mse = -1.0;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    run.iterations = iteration;
    run.pairs = TrimCorrespondences(search.Find(run.T, gate), options.trim_fraction);
    if (run.pairs.size() < min_pairs) {
      run.failure = std::to_string(run.pairs.size()) + " correspondences within " +
                    std::to_string(gate) + " m at iteration " + std::to_string(iteration) +
                    " (need " + std::to_string(min_pairs) + ")";
      return run;
    }
    double sum_sq = 0.0;
    for (const Correspondence& c : run.pairs) sum_sq += c.distance_sq;
    const double mse = sum_sq / static_cast<double>(run.pairs.size());

    const Pose2 step = SolveRigid(AccumulatePairs(source, target.points(), run.T, run.pairs,
                                                  options.kernel, options.kernel_scale));
    run.T = step * run.T;
    run.final_gate = gate;

    const bool small_step = step.translation().norm() < options.translation_epsilon &&
                            std::abs(step.theta()) < options.rotation_epsilon;
    const bool small_change =
        previous_mse >= 0.0 &&
        std::abs(previous_mse - mse) <= options.relative_error_epsilon * previous_mse;
    const double new_gate = std::clamp(options.gate_rmse_factor * std::sqrt(mse),
                                       options.min_correspondence_distance, gate);
    if (small_step || small_change) {
      run.converged = true;
      break;
    }
    // A shrinking gate drops the worst pairs and so lowers the error: it can delay the
    // relative-change test but never fake it.
    previous_mse = mse;
    gate = new_gate;
  }
  return run;
}

/// The status of a scored match: converged, not converged, or converged with low overlap.
void SetStatus(const IcpOptions& options, IcpResult& result) {
  if (!result.converged) {
    result.status = IcpStatus::kMaxIterations;
    result.message =
        "not converged after " + std::to_string(options.max_iterations) + " iterations";
  } else if (result.inlier_ratio < options.min_inlier_ratio) {
    result.converged = false;
    result.status = IcpStatus::kLowOverlap;
    result.message = "inlier ratio " + std::to_string(result.inlier_ratio) + " below " +
                     std::to_string(options.min_inlier_ratio);
  } else {
    result.status = IcpStatus::kConverged;
  }
}

}  // namespace

IcpResult Align(const PointCloud2& source, const KdTree2& target, const Pose2& guess,
                const IcpOptions& options, TargetNormals* shared_normals,
                CorrespondenceSearch* shared_search) {
  IcpResult result;
  result.T_target_source = guess;
  if (auto failure = InputProblem(source, target, options, result)) return *failure;

  std::optional<CorrespondenceSearch> own_search;
  CorrespondenceSearch& search =
      CorrespondenceSearch::SharedOrOwn(shared_search, own_search, source, target);
  const std::size_t min_pairs = std::max<std::size_t>(options.min_correspondences, 3);
  PointToPointRun run = IteratePointToPoint(source, target, guess, options, search, min_pairs);
  result.iterations = run.iterations;
  result.final_gate = run.final_gate;
  result.converged = run.converged;
  if (!run.failure.empty()) {
    result.T_target_source = run.T;
    return Fail(result, IcpStatus::kTooFewCorrespondences, run.failure);
  }

  std::optional<TargetNormals> own_normals;
  TargetNormals& normals = TargetNormals::SharedOrOwn(shared_normals, own_normals, target, options);
  if (result.converged && options.point_to_line_iterations > 0) {
    run.T = RefinePointToLine(source, target, run.T, result.final_gate,
                              options.point_to_line_iterations, options, &normals, &search);
    run.pairs = TrimCorrespondences(search.Find(run.T, result.final_gate), options.trim_fraction);
    if (run.pairs.size() < min_pairs) {
      result.T_target_source = run.T;
      return Fail(result, IcpStatus::kTooFewCorrespondences,
                  std::to_string(run.pairs.size()) + " correspondences within " +
                      std::to_string(result.final_gate) + " m after the point-to-line polish");
    }
  }
  Score(source, target, run.T, run.pairs, options, normals, result);
  SetStatus(options, result);
  return result;
}

}  // namespace slam2d
