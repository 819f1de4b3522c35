// SPDX-License-Identifier: MIT
#include "motion_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace slam2d::pipeline {

Eigen::Matrix3d OdometryCovariance(const Pose2& delta, const OdometryNoise& n) {
  const double d = delta.translation().norm();
  const double sxy = n.translation_noise * d + n.translation_floor;
  const double sth = n.rotation_noise * std::abs(delta.theta()) + n.translation_rotation_noise * d +
                     n.rotation_floor;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

Eigen::Matrix3d SafeInverse(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (m + m.transpose()));
  Eigen::Vector3d ev = es.eigenvalues();
  const double floor = std::max(1e-12, ev.maxCoeff() * 1e-12);
  for (int i = 0; i < 3; ++i) ev[i] = 1.0 / std::max(ev[i], floor);
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

Eigen::Matrix3d MatchCovariance(const Eigen::Matrix3d& info, const MatchNoiseFloor& floor) {
  // Regularise: a direction with (almost) no information gets a variance of 1e4 (100 m, rad).
  Eigen::Matrix3d cov = SafeInverse(info + Eigen::Matrix3d::Identity() * 1e-4);
  cov += Eigen::Vector3d(floor.translation * floor.translation,
                         floor.translation * floor.translation, floor.rotation * floor.rotation)
             .asDiagonal();
  return cov;
}

Pose2 FuseWithOdometry(const Pose2& icp_pose, const Eigen::Matrix3d& icp_information,
                       const Pose2& guess, const Eigen::Matrix3d& odometry_information) {
  const Eigen::Vector3d d = guess.between(icp_pose).vector();
  const Eigen::Matrix3d H = icp_information + odometry_information;
  const Eigen::Vector3d fused = H.ldlt().solve(icp_information * d);
  if (!fused.allFinite()) return icp_pose;
  return guess * Pose2::FromVector(fused);
}

Pose2 RemoveDegenerateMotion(const Pose2& guess, const Pose2& icp_pose,
                             const Eigen::Vector2d& weak_axis) {
  const double n = weak_axis.norm();
  if (!(n > 0.0)) return icp_pose;
  const Eigen::Vector2d w = weak_axis / n;
  const Pose2 d = guess.between(icp_pose);
  const Eigen::Vector2d t = d.translation() - w * w.dot(d.translation());
  return guess * Pose2(t, d.theta());
}

void KeepObserved(const Pose2& guess, const Eigen::Vector2d& unobserved, Pose2& measured,
                  Eigen::Matrix3d& cov) {
  measured = RemoveDegenerateMotion(guess, measured, unobserved);
  cov.topLeftCorner<2, 2>() += 1e4 * unobserved * unobserved.transpose();
}

Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& cov_a, const Pose2& T_world_a,
                                    const Pose2& T_a_b, const Eigen::Matrix3d& increment_cov) {
  const Pose2 T_world_b = T_world_a * T_a_b;
  Eigen::Matrix3d J1 = Eigen::Matrix3d::Identity();
  J1(0, 2) = -(T_world_b.y() - T_world_a.y());
  J1(1, 2) = T_world_b.x() - T_world_a.x();
  // The increment's covariance is expressed in frame b: rotated into the world, no lever.
  return J1 * cov_a * J1.transpose() + ChainStepCovariance(T_world_b, T_world_b, increment_cov);
}

Eigen::Matrix3d DriftCovariance(const Pose2& delta, const LoopClosureOptions& o) {
  const double sxy =
      o.drift_translation_floor + o.drift_translation_rate * delta.translation().norm();
  const double sth = o.drift_rotation_floor + o.drift_rotation_rate * std::abs(delta.theta());
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

double LargestPositionVariance(const Eigen::Matrix3d& cov) {
  // The larger eigenvalue of the symmetric 2x2 block, in closed form.
  const double a = cov(0, 0), c = cov(1, 1), b = 0.5 * (cov(0, 1) + cov(1, 0));
  return std::max(0.0, 0.5 * (a + c) + std::hypot(0.5 * (a - c), b));
}

double ScaledPositionSigma(const Eigen::Matrix3d& cov, double scale) {
  return std::sqrt(scale * LargestPositionVariance(cov));
}

Eigen::Matrix3d ChainStepCovariance(const Pose2& T_world_to, const Pose2& T_world_last,
                                    const Eigen::Matrix3d& edge_cov) {
  // A perturbation (dt, dtheta) of the node moves the last pose by R dt + dtheta * perp(lever).
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner<2, 2>() = T_world_to.rotation();
  J(0, 2) = -(T_world_last.y() - T_world_to.y());
  J(1, 2) = T_world_last.x() - T_world_to.x();
  return J * edge_cov * J.transpose();
}

std::vector<Eigen::Matrix3d> ChainGateCovariances(
    std::size_t last, const std::function<Pose2(std::size_t)>& pose,
    const std::function<Eigen::Matrix3d(std::size_t)>& edge_cov, const Eigen::Matrix3d& marginal,
    const std::vector<std::size_t>& candidates) {
  std::vector<Eigen::Matrix3d> covs(candidates.size(), marginal);
  const double marginal_sigma = ScaledPositionSigma(marginal, 1.0);
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return candidates[a] > candidates[b]; });
  const Pose2 T_last = pose(last);
  Eigen::Matrix3d chain = Eigen::Matrix3d::Zero();
  std::size_t next = last;  // chain sums what the edges into keyframes (next, last] add
  for (const std::size_t i : order) {
    while (next > candidates[i]) {
      chain += ChainStepCovariance(pose(next), T_last, edge_cov(next));
      --next;
    }
    if (ScaledPositionSigma(chain, 1.0) >= marginal_sigma) break;  // and for all older ones
    covs[i] = chain;
  }
  return covs;
}

double LoopClosureChi2(const Pose2& guess, const Pose2& measured, const Pose2& T_world_current,
                       const Eigen::Matrix3d& current_cov_world, double state_scale,
                       const Eigen::Matrix3d& match_cov) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() = T_world_current.rotation().transpose();
  const Eigen::Matrix3d cov = state_scale * (R * current_cov_world * R.transpose()) + match_cov;
  Eigen::Vector3d r = guess.between(measured).vector();
  r.z() = NormalizeAngle(r.z());
  return r.dot(SafeInverse(cov) * r);
}

double OdometryChi2(const Pose2& guess, const Pose2& match,
                    const Eigen::Matrix3d& odometry_information) {
  Eigen::Vector3d d = guess.between(match).vector();
  d.z() = NormalizeAngle(d.z());
  return d.dot(odometry_information * d);
}

bool InsideSearchWindow(const Pose2& guess, const Pose2& measured, double linear_window,
                        double angular_window) {
  const Eigen::Vector2d d = measured.translation() - guess.translation();
  return std::abs(d.x()) <= linear_window && std::abs(d.y()) <= linear_window &&
         std::abs(NormalizeAngle(measured.theta() - guess.theta())) <= angular_window;
}

bool BeyondHalfAliasPeriod(const Pose2& guess, const Pose2& measured,
                           const Eigen::Vector2d& alias) {
  const double period = alias.norm();
  return period > 0.0 && (measured.translation() - guess.translation()).norm() >= 0.5 * period;
}

}  // namespace slam2d::pipeline
