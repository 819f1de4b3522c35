// SPDX-License-Identifier: MIT
// Analytic edge Jacobians against central differences on random poses.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "slam2d/backend/se2_error.h"

namespace slam2d {
namespace {

Pose2 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> t(-20.0, 20.0), a(-3.14159, 3.14159);
  return {t(rng), t(rng), a(rng)};
}

Pose2 Perturb(const Pose2& p, int k, double h) {
  Eigen::Vector3d v = p.vector();
  v[k] += h;
  return Pose2::FromVector(v);
}

TEST(Se2Error, ErrorIsZeroForAnExactMeasurement) {
  const Pose2 xi(1.0, 2.0, 0.3), xj(-4.0, 0.5, -2.9);
  const Pose2 z = xi.between(xj);
  EXPECT_LT(EdgeError(xi, xj, z).norm(), 1e-12);
  EXPECT_LT(LinearizeEdge(xi, xj, z).error.norm(), 1e-12);
}

TEST(Se2Error, ErrorMatchesDefinition) {
  std::mt19937 rng(7);
  for (int n = 0; n < 1000; ++n) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng), z = RandomPose(rng);
    // e = t2v(Z^-1 Xi^-1 Xj) with homogeneous matrices, computed independently.
    const Eigen::Matrix3d m = z.matrix().inverse() * xi.matrix().inverse() * xj.matrix();
    const Eigen::Vector3d expected(m(0, 2), m(1, 2), std::atan2(m(1, 0), m(0, 0)));
    const Eigen::Vector3d e = LinearizeEdge(xi, xj, z).error;
    EXPECT_NEAR(e.x(), expected.x(), 1e-9);
    EXPECT_NEAR(e.y(), expected.y(), 1e-9);
    EXPECT_NEAR(NormalizeAngle(e.z() - expected.z()), 0.0, 1e-9);
    EXPECT_LT((EdgeError(xi, xj, z) - e).norm(), 1e-9);
  }
}

TEST(Se2Error, JacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(42);
  std::normal_distribution<double> small(0.0, 0.3);
  const double h = 1e-6;
  double worst = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng);
    // Measurements near the true relative pose (as in optimisation) and far from it.
    const Pose2 z = n % 2 == 0 ? xi.between(xj) * Pose2(small(rng), small(rng), small(rng))
                               : RandomPose(rng);
    const EdgeLinearization lin = LinearizeEdge(xi, xj, z);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d da = EdgeError(Perturb(xi, k, h), xj, z) - EdgeError(Perturb(xi, k, -h), xj, z);
      Eigen::Vector3d db = EdgeError(xi, Perturb(xj, k, h), z) - EdgeError(xi, Perturb(xj, k, -h), z);
      da.z() = NormalizeAngle(da.z());
      db.z() = NormalizeAngle(db.z());
      da /= 2 * h;
      db /= 2 * h;
      const double scale = 1.0 + lin.A.col(k).norm();
      worst = std::max(worst, (da - lin.A.col(k)).norm() / scale);
      worst = std::max(worst, (db - lin.B.col(k)).norm() / scale);
    }
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace slam2d
