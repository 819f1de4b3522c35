// SPDX-License-Identifier: MIT
// The noise sources have the configured statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slam2d/sim/lidar.h"
#include "slam2d/sim/odometry_model.h"
#include "slam2d/sim/random.h"

namespace slam2d::sim {
namespace {

struct Moments {
  double mean = 0, sd = 0;
};
Moments Stats(const std::vector<double>& v) {
  Moments m;
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (double x : v) m.sd += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(v.size() - 1));
  return m;
}

TEST(Rng, IsReproducibleAndPortable) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.Uniform(), b.Uniform());
  // mt19937_64's 10000th output for the default seed is fixed by the standard.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ull);
}

TEST(Rng, UniformAndNormalHaveTheirMoments) {
  Rng rng(3);
  const int n = 200000;
  std::vector<double> u(n), g(n);
  for (int i = 0; i < n; ++i) u[i] = rng.Uniform();
  for (int i = 0; i < n; ++i) g[i] = rng.Normal(2.0, 0.5);
  const Moments mu = Stats(u), mg = Stats(g);
  // Standard errors: 0.29/sqrt(n) = 6.5e-4 for the uniform mean, 0.5/sqrt(n) = 1.1e-3 for the
  // normal.
  EXPECT_NEAR(mu.mean, 0.5, 0.004);
  EXPECT_NEAR(mu.sd, std::sqrt(1.0 / 12.0), 0.003);
  EXPECT_NEAR(mg.mean, 2.0, 0.006);
  EXPECT_NEAR(mg.sd, 0.5, 0.005);
  // Tails: P(|z| > 2) = 4.55 %.
  int tail = 0;
  for (double x : g) tail += std::abs(x - 2.0) > 1.0;
  EXPECT_NEAR(tail / static_cast<double>(n), 0.0455, 0.002);
}

TEST(Lidar, RangeNoiseAndDropoutsHaveTheConfiguredStatistics) {
  World w;
  w.pillars.push_back({{0, 0}, 10.0, 0});  // inside a circle: every beam's true range is 10 m
  const RayCaster caster(w);
  LidarOptions o = FlaserLidar(181, 30.0);
  o.range_sigma = 0.02;
  o.range_resolution = 0.0;
  o.dropout_probability = 0.05;
  o.spurious_probability = 0.0;
  o.people_per_scan = 0.0;
  Rng rng(11);
  std::vector<double> returns;
  std::size_t dropped = 0, total = 0;
  for (int s = 0; s < 500; ++s) {
    for (float r : SimulateScan(caster, Pose2(0, 0, 0.1 * s), o, rng)) {
      ++total;
      if (r == 30.0f) {
        ++dropped;
      } else {
        returns.push_back(r);
      }
    }
  }
  const Moments m = Stats(returns);
  EXPECT_NEAR(m.mean, 10.0, 0.0005);  // se 0.02 / sqrt(86000) = 7e-5
  EXPECT_NEAR(m.sd, 0.02, 0.0005);
  EXPECT_NEAR(dropped / static_cast<double>(total), 0.05, 0.004);  // se 7e-4
}

TEST(Lidar, NoReturnIsStoredExactlyAtMaxRangeAndRealReturnsStayBelow) {
  World w;
  w.polygons.push_back({{{5, -100}, {5, 100}}, false, false, 0});  // one wall 5 m ahead
  const RayCaster caster(w);
  LidarOptions o = FlaserLidar(360, 8.0);
  Rng rng(5);
  const std::vector<float> r = SimulateScan(caster, Pose2(0, 0, 0), o, rng);
  ASSERT_EQ(r.size(), 360u);
  EXPECT_FLOAT_EQ(r[0], 8.0f);  // -90 deg: parallel to the wall
  int hits = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double a = o.angle_min + i * o.angle_increment;
    const double truth = std::abs(std::cos(a)) > 1e-9 ? 5.0 / std::cos(a) : 1e9;
    if (truth > 8.0) {
      EXPECT_EQ(r[i], 8.0f) << i;
    } else if (r[i] != 8.0f) {
      ++hits;
      EXPECT_LT(r[i], 8.0f - 0.015f);
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_DOUBLE_EQ(o.angle_increment, 3.14159265358979323846 / 360.0);
  EXPECT_DOUBLE_EQ(FlaserLidar(181).angle_increment, 3.14159265358979323846 / 180.0);
}

TEST(OdometryModel, DecomposeAndComposeAreInverse) {
  const Pose2 a(1, 2, 0.3), b(2.5, 1.2, -2.0);
  const Pose2 rel = OdometryCompose(OdometryDecompose(a, b));
  EXPECT_TRUE((a * rel).isApprox(b, 1e-12));
}

TEST(OdometryModel, SampledMotionHasTable56Variances) {
  OdometryNoise n;
  n.alpha1 = 0.01;
  n.alpha2 = 0.02;
  n.alpha3 = 0.03;
  n.alpha4 = 0.04;
  n.translation_scale = 1.02;
  n.rotation_scale = 0.97;
  const Eigen::Vector3d u(0.2, 0.5, -0.1);
  Rng rng(9);
  std::vector<double> r1, t, r2;
  for (int i = 0; i < 100000; ++i) {
    const Eigen::Vector3d s = SampleOdometryMotion(u, n, rng);
    r1.push_back(s[0]);
    t.push_back(s[1]);
    r2.push_back(s[2]);
  }
  const double sd1 = std::sqrt(0.01 * 0.04 + 0.02 * 0.25);
  const double sdt = std::sqrt(0.03 * 0.25 + 0.04 * (0.04 + 0.01));
  const double sd2 = std::sqrt(0.01 * 0.01 + 0.02 * 0.25);
  const Moments m1 = Stats(r1), mt = Stats(t), m2 = Stats(r2);
  EXPECT_NEAR(m1.mean, 0.97 * 0.2, 4 * sd1 / std::sqrt(1e5));
  EXPECT_NEAR(mt.mean, 1.02 * 0.5, 4 * sdt / std::sqrt(1e5));
  EXPECT_NEAR(m2.mean, 0.97 * -0.1, 4 * sd2 / std::sqrt(1e5));
  EXPECT_NEAR(m1.sd, sd1, 0.02 * sd1);
  EXPECT_NEAR(mt.sd, sdt, 0.02 * sdt);
  EXPECT_NEAR(m2.sd, sd2, 0.02 * sd2);
}

TEST(OdometryModel, StandingStillDoesNotDrift) {
  Trajectory truth;
  for (int k = 0; k < 50; ++k) truth.push_back({0.1 * k, Pose2(3, 4, 1)});
  Rng rng(1);
  for (const Pose2& p : SimulateOdometry(truth, OdometryNoise{}, rng))
    EXPECT_TRUE(p.isApprox(Pose2(), 1e-15));
}

}  // namespace
}  // namespace slam2d::sim
