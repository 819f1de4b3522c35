// SPDX-License-Identifier: MIT
#include "slam2d/core/pose2.h"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <utility>

namespace slam2d {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double NormalizeAngle(double a) {
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Pose2::Pose2(double x, double y, double theta) : x_(x), y_(y), theta_(NormalizeAngle(theta)) {}

Eigen::Matrix2d Pose2::rotation() const { return Eigen::Rotation2Dd(theta_).toRotationMatrix(); }

Eigen::Matrix3d Pose2::matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = rotation();
  m(0, 2) = x_;
  m(1, 2) = y_;
  return m;
}

Pose2 Pose2::operator*(const Pose2& rhs) const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return {x_ + c * rhs.x_ - s * rhs.y_, y_ + s * rhs.x_ + c * rhs.y_, theta_ + rhs.theta_};
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return {x_ + c * p.x() - s * p.y(), y_ + s * p.x() + c * p.y()};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return {-c * x_ - s * y_, s * x_ - c * y_, -theta_};
}

// V(w) = [sin w / w, -(1 - cos w) / w; (1 - cos w) / w, sin w / w]; t = V v.
namespace {
/// The entries a = sin(w)/w and b = (1 - cos(w))/w of V(w), with their series near w = 0.
std::pair<double, double> VEntries(double w) {
  if (std::abs(w) < 1e-9) return {1.0 - w * w / 6.0, 0.5 * w};
  return {std::sin(w) / w, (1.0 - std::cos(w)) / w};
}
}  // namespace

Pose2 Pose2::Exp(const Eigen::Vector3d& xi) {
  const double w = xi.z();
  const auto [a, b] = VEntries(w);
  return {a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), w};
}

Eigen::Vector3d Pose2::Log() const {
  const double w = theta_;
  const auto [a, b] = VEntries(w);
  // Inverse of [a -b; b a] is [a b; -b a] / (a^2 + b^2).
  const double d = a * a + b * b;
  return {(a * x_ + b * y_) / d, (-b * x_ + a * y_) / d, w};
}

bool Pose2::isApprox(const Pose2& o, double tol) const {
  return std::abs(x_ - o.x_) <= tol && std::abs(y_ - o.y_) <= tol &&
         std::abs(NormalizeAngle(theta_ - o.theta_)) <= tol;
}

Pose2 Interpolate(const Pose2& a, const Pose2& b, double f) {
  const double dtheta = NormalizeAngle(b.theta() - a.theta());
  return {a.x() + f * (b.x() - a.x()), a.y() + f * (b.y() - a.y()), a.theta() + f * dtheta};
}

std::ostream& operator<<(std::ostream& os, const Pose2& p) {
  const auto flags = os.flags();
  const auto precision = os.precision();
  os << std::setprecision(9) << "Pose2(x=" << p.x() << ", y=" << p.y() << ", theta=" << p.theta()
     << ")";
  os.flags(flags);
  os.precision(precision);
  return os;
}

}  // namespace slam2d
