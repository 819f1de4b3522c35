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
  cov += Eigen::Vector3d(floor.translation * floor.translation, floor.translation * floor.translation,
                         floor.rotation * floor.rotation)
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

Pose2 RemoveDegenerateMotion(const Pose2& guess, const Pose2& icp_pose, const Eigen::Vector2d& weak_axis) {
  const double n = weak_axis.norm();
  if (!(n > 0.0)) return icp_pose;
  const Eigen::Vector2d w = weak_axis / n;
  const Pose2 d = guess.between(icp_pose);
  const Eigen::Vector2d t = d.translation() - w * w.dot(d.translation());
  return guess * Pose2(t, d.theta());
}

Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& cov_a, const Pose2& T_world_a,
                                    const Pose2& T_a_b, const Eigen::Matrix3d& increment_cov) {
  const Pose2 T_world_b = T_world_a * T_a_b;
  Eigen::Matrix3d J1 = Eigen::Matrix3d::Identity();
  J1(0, 2) = -(T_world_b.y() - T_world_a.y());
  J1(1, 2) = T_world_b.x() - T_world_a.x();
  // The increment's covariance is expressed in frame b; rotate it into the world.
  Eigen::Matrix3d J2 = Eigen::Matrix3d::Identity();
  J2.topLeftCorner<2, 2>() = T_world_b.rotation();
  return J1 * cov_a * J1.transpose() + J2 * increment_cov * J2.transpose();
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

bool InsideSearchWindow(const Pose2& guess, const Pose2& measured, double linear_window,
                        double angular_window) {
  const Eigen::Vector2d d = measured.translation() - guess.translation();
  return std::abs(d.x()) <= linear_window && std::abs(d.y()) <= linear_window &&
         std::abs(NormalizeAngle(measured.theta() - guess.theta())) <= angular_window;
}

bool BeyondHalfAliasPeriod(const Pose2& guess, const Pose2& measured, const Eigen::Vector2d& alias) {
  const double period = alias.norm();
  return period > 0.0 && (measured.translation() - guess.translation()).norm() >= 0.5 * period;
}

}  // namespace slam2d::pipeline
