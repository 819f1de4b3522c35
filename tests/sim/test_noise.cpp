// SPDX-License-Identifier: MIT
// The noise sources have the configured statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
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
  // Rng(5489) runs mt19937_64 from its default seed, whose 10000th output the C++ standard
  // fixes at 9981545732273789042: Uniform() is its top 53 bits, Index(n) (no rejection below
  // 2^64 - 2^64 mod n) the output mod n. Each call takes one output.
  Rng u(5489), k(5489);
  for (int i = 0; i < 9999; ++i) {
    u.Uniform();
    k.Index(1000);
  }
  EXPECT_EQ(u.Uniform(), 4873801627086811.0 / 9007199254740992.0);  // (x >> 11) / 2^53
  EXPECT_EQ(k.Index(1000), 42u);                                    // x mod 1000
}

TEST(Rng, StreamSeedsAreSplitMix64) {
  // SplitMix64 (Steele, Lea, Flood 2014) from state 0 gives 0xe220a8397b1dcdaf,
  // 0x6e789e6aa1b965f4, 0x06c45d188009454f: StreamSeed(0, k) is its output k + 1.
  EXPECT_EQ(StreamSeed(0, 0), 0xe220a8397b1dcdafull);
  EXPECT_EQ(StreamSeed(0, 1), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(StreamSeed(0, 2), 0x06c45d188009454full);
  EXPECT_NE(StreamSeed(1, 0), StreamSeed(0, 0));
}

TEST(Rng, IndexAndBernoulliAreUniform) {
  Rng rng(8);
  const int n = 70000, bins = 7;
  std::vector<int> count(bins, 0);
  for (int i = 0; i < n; ++i) ++count[rng.Index(bins)];
  // Pearson chi-square, 6 degrees of freedom: P(chi2 > 22.46) = 0.001.
  double chi2 = 0.0;
  for (int c : count) chi2 += (c - n / bins) * (c - n / bins) / static_cast<double>(n / bins);
  EXPECT_LT(chi2, 22.46);
  int heads = 0;
  for (int i = 0; i < n; ++i) heads += rng.Bernoulli(0.3);
  EXPECT_NEAR(heads / static_cast<double>(n), 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  Rng never(1);
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(never.Bernoulli(0.0));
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

/// Every reading of 300 scans from the centre of a 10 m pillar (every true range 10 m).
std::vector<float> ReadingsInsideCircle(const LidarOptions& o, std::uint64_t seed) {
  World w;
  w.pillars.push_back({{0, 0}, 10.0, 0});
  const RayCaster caster(w);
  Rng rng(seed);
  std::vector<float> all;
  for (int s = 0; s < 300; ++s) {
    for (float r : SimulateScan(caster, Pose2(0, 0, 0.1 * s), o, rng)) all.push_back(r);
  }
  return all;
}

LidarOptions QuietLidar() {
  LidarOptions o = FlaserLidar(181, 30.0);
  o.range_sigma = 0.0;
  o.range_resolution = 0.0;
  o.dropout_probability = 0.0;
  o.spurious_probability = 0.0;
  o.people_per_scan = 0.0;
  return o;
}

TEST(Lidar, SpuriousReturnsAreUniformBelowTheTrueRange) {
  LidarOptions o = QuietLidar();
  o.spurious_probability = 0.3;
  std::vector<double> spurious;
  const std::vector<float> all = ReadingsInsideCircle(o, 12);
  for (float r : all) {
    if (r != 10.0f) spurious.push_back(r);  // the true range casts to exactly 10.0f
  }
  const double n = static_cast<double>(all.size());
  EXPECT_NEAR(spurious.size() / n, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  // Uniform on [min_range, 10): mean 5.025 m, sd 9.95 / sqrt(12) = 2.872 m.
  const Moments m = Stats(spurious);
  const double se = 2.872 / std::sqrt(static_cast<double>(spurious.size()));
  EXPECT_NEAR(m.mean, 0.5 * (o.min_range + 10.0), 4 * se);
  EXPECT_NEAR(m.sd, (10.0 - o.min_range) / std::sqrt(12.0), 0.04);  // se 0.010
  for (double r : spurious) ASSERT_GE(r, o.min_range - 1e-6);
  // A quarter of the interval holds a quarter of them.
  std::size_t low = 0;
  for (double r : spurious) low += r < o.min_range + 0.25 * (10.0 - o.min_range);
  EXPECT_NEAR(low / static_cast<double>(spurious.size()), 0.25, 0.015);  // se 0.0034
}

TEST(Lidar, ReadingsAreRoundedAndRealReturnsStayBelowNoReturn) {
  // max_range just past the wall: a real return is clamped to max_range - 2 cm = 9.99 m, and
  // rounded to 1 cm, so it reads 9.99 m when the noisy range is at least 9.985 m: with sigma
  // 5 cm, P(noise >= -1.5 cm) = Phi(0.3) = 0.6179 of the readings.
  LidarOptions o = QuietLidar();
  o.max_range = 10.01;
  o.range_sigma = 0.05;
  o.range_resolution = 0.01;
  const std::vector<float> all = ReadingsInsideCircle(o, 13);
  std::size_t clamped = 0;
  for (float r : all) {
    ASSERT_LE(r, 9.99f + 1e-5f);  // never "no return" (10.01), never above the clamp
    const double steps = static_cast<double>(r) / 0.01;
    ASSERT_NEAR(steps, std::round(steps), 1e-3) << r;  // a multiple of the resolution
    clamped += std::abs(r - 9.99f) < 1e-5f;
  }
  const double n = static_cast<double>(all.size());
  EXPECT_NEAR(clamped / n, 0.6179, 4 * std::sqrt(0.6179 * 0.3821 / n));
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

TEST(OdometryModel, SystematicErrorsScaleDistanceAndTurn) {
  OdometryNoise n;
  n.alpha1 = n.alpha2 = n.alpha3 = n.alpha4 = 0.0;  // the scale errors alone
  Trajectory straight, turn;
  for (int k = 0; k <= 10; ++k) {
    straight.push_back({0.1 * k, Pose2(2.0, 1.0, 0.3) * Pose2(0.5 * k, 0.0, 0.0)});
    turn.push_back({0.1 * k, Pose2(2.0, 1.0, 0.1 * k)});
  }
  Rng rng(2);
  const std::vector<Pose2> a = SimulateOdometry(straight, n, rng);
  ASSERT_EQ(a.size(), straight.size());
  EXPECT_TRUE(a.back().isApprox(Pose2(1.01 * 5.0, 0.0, 0.0), 1e-12)) << a.back();
  const Pose2 start(-3.0, 4.0, 2.0);
  const std::vector<Pose2> b = SimulateOdometry(turn, n, rng, start);
  EXPECT_TRUE(b.front().isApprox(start, 1e-15));
  EXPECT_TRUE(b.back().isApprox(start * Pose2(0.0, 0.0, 0.99 * 1.0), 1e-12)) << b.back();
}

TEST(OdometryModel, OneSimulatedStepHasTheComposedDistribution) {
  // A 1 m step straight ahead, rot1 = rot2 = 0: rot1', rot2' ~ N(0, a2), trans' ~ 1 + N(0, a3),
  // composed (trans' cos rot1', trans' sin rot1', rot1' + rot2'). For a normal angle,
  // E[cos] = exp(-a2 / 2) and E[sin^2] = (1 - exp(-2 a2)) / 2.
  OdometryNoise n;
  n.alpha1 = n.alpha4 = 0.0;
  n.alpha2 = 0.01;
  n.alpha3 = 0.02;
  n.translation_scale = n.rotation_scale = 1.0;
  const Trajectory truth = {{0.0, Pose2(1.0, 2.0, 0.5)},
                            {0.1, Pose2(1.0, 2.0, 0.5) * Pose2(1.0, 0.0, 0.0)}};
  Rng rng(21);
  const int draws = 100000;
  std::vector<double> x, y, th;
  for (int i = 0; i < draws; ++i) {
    const Pose2 p = SimulateOdometry(truth, n, rng)[1];
    x.push_back(p.x());
    y.push_back(p.y());
    th.push_back(p.theta());
  }
  const Moments mx = Stats(x), my = Stats(y), mt = Stats(th);
  const double se = 1.0 / std::sqrt(static_cast<double>(draws));
  EXPECT_NEAR(mx.mean, std::exp(-0.5 * n.alpha2), 4 * mx.sd * se);  // 0.99501, not 1
  EXPECT_NEAR(my.mean, 0.0, 4 * my.sd * se);
  EXPECT_NEAR(my.sd, std::sqrt((1.0 + n.alpha3) * 0.5 * (1.0 - std::exp(-2.0 * n.alpha2))),
              0.01 * my.sd);
  EXPECT_NEAR(mt.mean, 0.0, 4 * mt.sd * se);
  EXPECT_NEAR(mt.sd, std::sqrt(2.0 * n.alpha2), 0.01 * mt.sd);
}

TEST(OdometryModel, HeadingDriftIsARandomWalkOverTheSteps) {
  // 20 straight steps of 0.25 m: the heading is the sum of 40 independent N(0, a2 t^2) turns.
  OdometryNoise n;
  n.alpha2 = 0.01;
  Trajectory truth;
  for (int k = 0; k <= 20; ++k) truth.push_back({0.1 * k, Pose2(0.25 * k, 0.0, 0.0)});
  Rng rng(22);
  std::vector<double> th;
  for (int i = 0; i < 20000; ++i) th.push_back(SimulateOdometry(truth, n, rng).back().theta());
  EXPECT_NEAR(Stats(th).sd, std::sqrt(2.0 * 20 * n.alpha2 * 0.25 * 0.25), 0.02 * 0.158);
}

}  // namespace
}  // namespace slam2d::sim
