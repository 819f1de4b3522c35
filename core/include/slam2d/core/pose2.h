// SPDX-License-Identifier: MIT
// Rigid motion in the plane, SE(2).
#pragma once

#include <Eigen/Core>
#include <iosfwd>

namespace slam2d {

/// Wraps an angle to (-pi, pi].
double NormalizeAngle(double angle_rad);

/// A pose (x, y, theta) in SE(2): translation in metres, heading in radians, kept in (-pi, pi].
/// Tangent vectors and `vector()` use the order [x, y, theta] everywhere in slam2d.
/// Frames go into names: `T_world_robot * p_robot == p_world`.
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double theta);
  Pose2(const Eigen::Vector2d& t, double theta) : Pose2(t.x(), t.y(), theta) {}

  static Pose2 Identity() { return {}; }
  /// v2t of Grisetti et al. 2010: [x, y, theta] -> pose.
  static Pose2 FromVector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
  /// Group exponential of a twist [vx, vy, omega] (exact, not the v2t shortcut).
  static Pose2 Exp(const Eigen::Vector3d& xi);

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }
  Eigen::Matrix2d rotation() const;
  /// t2v: [x, y, theta].
  Eigen::Vector3d vector() const { return {x_, y_, theta_}; }
  /// Group logarithm, inverse of Exp.
  Eigen::Vector3d Log() const;
  /// Homogeneous 3x3 matrix.
  Eigen::Matrix3d matrix() const;

  Pose2 operator*(const Pose2& rhs) const;
  Pose2& operator*=(const Pose2& rhs) { return *this = *this * rhs; }
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  Pose2 inverse() const;
  /// this^-1 * other: `other` expressed in this pose's frame.
  Pose2 between(const Pose2& other) const { return inverse() * other; }

  /// Equal within `tol` in translation (m) and in the wrapped angle difference (rad).
  bool isApprox(const Pose2& other, double tol = 1e-9) const;

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

/// Interpolates between two poses: translation linearly, heading along the shorter arc.
Pose2 Interpolate(const Pose2& a, const Pose2& b, double fraction);

std::ostream& operator<<(std::ostream& os, const Pose2& pose);

}  // namespace slam2d
