// SPDX-License-Identifier: MIT
#include "slam2d/core/pose2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

namespace slam2d {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose2 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-10.0, 10.0), th(-kPi, kPi);
  return {xy(rng), xy(rng), th(rng)};
}

TEST(Pose2, NormalizeAngleRange) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(kPi), kPi);
  EXPECT_NEAR(NormalizeAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-2 * kPi - 0.1), -0.1, 1e-12);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double n = NormalizeAngle(a);
    EXPECT_GT(n, -kPi);
    EXPECT_LE(n, kPi);
    EXPECT_NEAR(std::cos(n), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(n), std::sin(a), 1e-9);
  }
}

TEST(Pose2, GroupIdentitiesOnRandomPoses) {
  std::mt19937 rng(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng), c = RandomPose(rng);
    EXPECT_TRUE((a * a.inverse()).isApprox(Pose2::Identity(), 1e-9)) << a;
    EXPECT_TRUE((a.inverse() * a).isApprox(Pose2::Identity(), 1e-9)) << a;
    EXPECT_TRUE(((a * b) * c).isApprox(a * (b * c), 1e-9));
    EXPECT_TRUE((a * a.between(b)).isApprox(b, 1e-9));
    EXPECT_TRUE(Pose2::Exp(a.Log()).isApprox(a, 1e-9)) << a;
    EXPECT_TRUE(Pose2::FromVector(a.vector()).isApprox(a, 1e-12));
    // Matrix form agrees with composition.
    const Eigen::Matrix3d m = a.matrix() * b.matrix();
    const Pose2 ab = a * b;
    EXPECT_NEAR(m(0, 2), ab.x(), 1e-9);
    EXPECT_NEAR(m(1, 2), ab.y(), 1e-9);
    EXPECT_NEAR(std::atan2(m(1, 0), m(0, 0)), ab.theta(), 1e-9);
    // Point transform agrees with the homogeneous matrix.
    const Eigen::Vector2d p(0.3 * i - 7.0, 1.5);
    const Eigen::Vector3d ph = a.matrix() * Eigen::Vector3d(p.x(), p.y(), 1.0);
    EXPECT_TRUE((a * p).isApprox(ph.head<2>(), 1e-12));
  }
}

TEST(Pose2, ExpOfPureTranslationAndSmallAngle) {
  EXPECT_TRUE(Pose2::Exp({1.0, 2.0, 0.0}).isApprox(Pose2(1.0, 2.0, 0.0)));
  // Quarter circle of radius 1: twist [pi/2, 0, pi/2] ends at (1, 1) heading pi/2.
  EXPECT_TRUE(Pose2::Exp({kPi / 2, 0.0, kPi / 2}).isApprox(Pose2(1.0, 1.0, kPi / 2), 1e-12));
  const Eigen::Vector3d xi(0.5, -0.2, 1e-12);
  EXPECT_TRUE(Pose2::Exp(xi).Log().isApprox(xi, 1e-12));
}

TEST(Pose2, InterpolateTakesShortestArc) {
  const Pose2 a(0.0, 0.0, kPi - 0.1), b(2.0, 4.0, -kPi + 0.1);
  const Pose2 mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(mid.x(), 1.0, 1e-12);
  EXPECT_NEAR(mid.y(), 2.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.theta()), kPi, 1e-12);
  EXPECT_TRUE(Interpolate(a, b, 0.0).isApprox(a));
  EXPECT_TRUE(Interpolate(a, b, 1.0).isApprox(b));
}

TEST(Pose2, PrintsItself) {
  std::ostringstream os;
  os << Pose2(1.0, -2.0, 0.5);
  EXPECT_EQ(os.str(), "Pose2(x=1, y=-2, theta=0.5)");
}

}  // namespace
}  // namespace slam2d
