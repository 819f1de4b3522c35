// SPDX-License-Identifier: MIT
// The information matrix and degeneracy analysis of an ICP match.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "slam2d/frontend/icp.h"

namespace slam2d {

Eigen::Vector2d EstimateNormal(const KdTree2& target, std::size_t index, std::size_t neighbors,
                               double radius) {
  constexpr std::size_t kMaxNeighbors = 32;
  std::array<Neighbor, kMaxNeighbors> buffer;
  // Only neighbours within the radius count: the search is bounded by it.
  const std::size_t found =
      target.Knn(target.points()[index],
                 std::span<Neighbor>(buffer.data(), std::min(neighbors, kMaxNeighbors)),
                 std::nextafter(radius, std::numeric_limits<double>::infinity()));
  const double radius_sq = radius * radius;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < found && buffer[i].distance_sq <= radius_sq; ++i) {  // sorted
    const Eigen::Vector2d& q = target.points()[buffer[i].index];
    sum += q;
    sxx += q.x() * q.x();
    sxy += q.x() * q.y();
    syy += q.y() * q.y();
    ++n;
  }
  if (n < 3) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d m = sum / n;
  const double a = sxx / n - m.x() * m.x(), b = sxy / n - m.x() * m.y(),
               c = syy / n - m.y() * m.y();
  // Closed-form eigen-decomposition of [[a, b], [b, c]]: the major axis is at
  // phi = atan2(2b, a - c) / 2, the normal perpendicular to it.
  const double mean = 0.5 * (a + c), half_diff = std::hypot(0.5 * (a - c), b);
  const double major = mean + half_diff, minor = mean - half_diff;
  // A line has one small and one large spread; a blob or corner does not define a normal.
  if (!(major > 0.0) || minor > 0.1 * major) return Eigen::Vector2d::Zero();
  const double phi = 0.5 * std::atan2(2.0 * b, a - c);
  return {-std::sin(phi), std::cos(phi)};
}

TargetNormals::TargetNormals(const KdTree2& target, std::size_t neighbors, double radius)
    : target_(&target),
      neighbors_(neighbors),
      radius_(radius),
      normals_(target.size()),
      fitted_(target.size(), 0) {}

const Eigen::Vector2d& TargetNormals::operator[](std::size_t index) {
  if (!fitted_[index]) {
    normals_[index] = EstimateNormal(*target_, index, neighbors_, radius_);
    fitted_[index] = 1;
  }
  return normals_[index];
}

bool TargetNormals::Serves(const KdTree2& target, const IcpOptions& options) const {
  return target_ == &target && normals_.size() == target.size() &&
         neighbors_ == options.normal_neighbors && radius_ == options.normal_radius;
}

TargetNormals& TargetNormals::SharedOrOwn(TargetNormals* shared,
                                          std::optional<TargetNormals>& own,
                                          const KdTree2& target, const IcpOptions& options) {
  if (shared != nullptr && shared->Serves(target, options)) return *shared;
  return own.emplace(target, options.normal_neighbors, options.normal_radius);
}

Eigen::Matrix3d PointToLineInformation(const PointCloud2& source, const KdTree2& target,
                                       const Pose2& T_target_source,
                                       const std::vector<Correspondence>& pairs,
                                       const IcpOptions& options) {
  TargetNormals normals(target, options.normal_neighbors, options.normal_radius);
  return PointToLineInformation(source, target, T_target_source, pairs, options, normals);
}

Eigen::Matrix3d PointToLineInformation(const PointCloud2& source, const KdTree2& target,
                                       const Pose2& T_target_source,
                                       const std::vector<Correspondence>& pairs,
                                       const IcpOptions& options, TargetNormals& normals) {
  const Eigen::Matrix2d R = T_target_source.rotation();
  const Eigen::Vector2d t = T_target_source.translation();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double sum_r2 = 0.0;
  int n = 0;
  // Several source points often share a target point: each target normal is fitted once.
  for (const Correspondence& c : pairs) {
    const Eigen::Vector2d& normal = normals[c.target];
    if (normal.isZero()) continue;
    const Eigen::Vector2d& p = source[c.source];
    const double r = normal.dot(R * p + t - target.points()[c.target]);
    // d/d(delta) of n . (R (p + dt + dth * perp(p)) + t): [n_s, p x n_s], n_s = R^T n.
    const Eigen::Vector2d ns = R.transpose() * normal;
    const Eigen::Vector3d J(ns.x(), ns.y(), p.x() * ns.y() - p.y() * ns.x());
    H += J * J.transpose();
    sum_r2 += r * r;
    ++n;
  }
  if (n < 4) return Eigen::Matrix3d::Zero();
  const double variance =
      std::max(sum_r2 / (n - 3), options.min_residual_std * options.min_residual_std);
  return H / variance;
}

Degeneracy AnalyzeDegeneracy(const Eigen::Matrix3d& information, double degeneracy_ratio) {
  Degeneracy d;
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(information);
  d.min_eigenvalue = eig.eigenvalues()(0);
  d.max_eigenvalue = eig.eigenvalues()(2);
  d.weakest_direction = eig.eigenvectors().col(0);
  d.condition_number = d.min_eigenvalue > 0.0 ? d.max_eigenvalue / d.min_eigenvalue : inf;

  // Marginal information of the translation: heading eliminated by its Schur complement.
  Eigen::Matrix2d S = information.topLeftCorner<2, 2>();
  const double o_tt = information(2, 2);
  if (o_tt > 0.0)
    S -= information.topRightCorner<2, 1>() * information.bottomLeftCorner<1, 2>() / o_tt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig_t(S);
  const double lo = eig_t.eigenvalues()(0), hi = eig_t.eigenvalues()(1);
  d.weakest_translation = eig_t.eigenvectors().col(0);
  d.weakest_translation_std = lo > 0.0 ? 1.0 / std::sqrt(lo) : inf;
  d.translation_ratio = lo > 0.0 ? hi / lo : inf;
  d.degenerate = !(d.translation_ratio <= degeneracy_ratio) || !(o_tt > 0.0);
  return d;
}

}  // namespace slam2d
