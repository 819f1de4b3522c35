// SPDX-License-Identifier: MIT
// FastAtan2 against std::atan2: its stated error bound over directions all round the circle,
// near the axes, the diagonals and the octants' reduction point, at every scale.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "slam2d/core/bearing.h"

namespace slam2d {
namespace {

double AngleGap(double a, double b) {
  double d = std::abs(a - b);
  return std::min(d, 2.0 * std::numbers::pi - d);  // pi and -pi are the same bearing
}

TEST(FastAtan2, WithinItsBoundAllRoundTheCircle) {
  double worst = 0.0;
  constexpr int kSteps = 2000000;
  for (int i = 0; i <= kSteps; ++i) {
    const double a = -std::numbers::pi + 2.0 * std::numbers::pi * i / kSteps;
    const double y = std::sin(a), x = std::cos(a);
    worst = std::max(worst, AngleGap(FastAtan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LT(worst, kFastAtan2MaxError);
  EXPECT_LT(worst, 1.2e-11);  // the first term the series leaves out, 1.1e-11, and rounding
}

TEST(FastAtan2, WithinItsBoundNearTheAxesDiagonalsAndReductionPointAtEveryScale) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> tiny(-1e-9, 1e-9), scale_exp(-30.0, 30.0);
  const double pi12 = std::numbers::pi / 12.0;
  // Directions at and beside the axes, the diagonals and tan(pi / 12), in every quadrant.
  const double special[] = {0.0, pi12, std::numbers::pi / 4.0, 5.0 * pi12, std::numbers::pi / 2.0};
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double base = special[i % 5] + (i / 5 % 4) * std::numbers::pi / 2.0 - std::numbers::pi;
    const double a = base + (i % 3 == 0 ? 0.0 : tiny(rng));
    const double r = std::pow(10.0, scale_exp(rng));
    const double y = r * std::sin(a), x = r * std::cos(a);
    worst = std::max(worst, AngleGap(FastAtan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LT(worst, kFastAtan2MaxError);
  // Signed zeros on the axes, as std::atan2 gives them.
  EXPECT_EQ(FastAtan2(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(FastAtan2(0.0, -1.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(FastAtan2(-0.0, -1.0), -std::numbers::pi);
  EXPECT_DOUBLE_EQ(FastAtan2(1.0, 0.0), std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(FastAtan2(-1.0, -0.0), -std::numbers::pi / 2.0);
  // No bearing at the origin or from non-finite input: NaN, never a made-up angle.
  EXPECT_TRUE(std::isnan(FastAtan2(0.0, 0.0)));
  EXPECT_TRUE(std::isnan(FastAtan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
}

}  // namespace
}  // namespace slam2d
