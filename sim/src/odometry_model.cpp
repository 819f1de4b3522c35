// SPDX-License-Identifier: MIT
#include "slam2d/sim/odometry_model.h"

#include <cmath>

namespace slam2d::sim {

Eigen::Vector3d OdometryDecompose(const Pose2& from, const Pose2& to) {
  const Eigen::Vector2d d = to.translation() - from.translation();
  const double trans = d.norm();
  const double rot1 = trans < 1e-9 ? 0.0 : NormalizeAngle(std::atan2(d.y(), d.x()) - from.theta());
  const double rot2 = NormalizeAngle(to.theta() - from.theta() - rot1);
  return {rot1, trans, rot2};
}

Pose2 OdometryCompose(const Eigen::Vector3d& u) {
  return {u[1] * std::cos(u[0]), u[1] * std::sin(u[0]), u[0] + u[2]};
}

Eigen::Vector3d SampleOdometryMotion(const Eigen::Vector3d& u, const OdometryNoise& n, Rng& rng) {
  const double r1 = u[0], t = u[1], r2 = u[2];
  // Always three draws, so the stream stays aligned whatever the motion.
  const double e1 = rng.Normal(), e2 = rng.Normal(), e3 = rng.Normal();
  const double s1 = std::sqrt(n.alpha1 * r1 * r1 + n.alpha2 * t * t);
  const double st = std::sqrt(n.alpha3 * t * t + n.alpha4 * (r1 * r1 + r2 * r2));
  const double s2 = std::sqrt(n.alpha1 * r2 * r2 + n.alpha2 * t * t);
  return {n.rotation_scale * r1 + s1 * e1, n.translation_scale * t + st * e2,
          n.rotation_scale * r2 + s2 * e3};
}

std::vector<Pose2> SimulateOdometry(const Trajectory& truth, const OdometryNoise& noise, Rng& rng,
                                    const Pose2& odom_start) {
  std::vector<Pose2> odom;
  odom.reserve(truth.size());
  if (truth.empty()) return odom;
  odom.push_back(odom_start);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Eigen::Vector3d u = OdometryDecompose(truth[k - 1].pose, truth[k].pose);
    odom.push_back(odom.back() * OdometryCompose(SampleOdometryMotion(u, noise, rng)));
  }
  return odom;
}

}  // namespace slam2d::sim
