// SPDX-License-Identifier: MIT
// RecoverAngle: a float32 angle that is the rounding of a simple fraction of pi reads as it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "float_angle.h"

namespace {

TEST(FloatAngle, RecoversTheFractionsOfPiLasersUse) {
  // 1 deg, 0.5 deg, 0.25 deg, 360/1024 deg (Hokuyo URG), 0.36 deg, -90 deg, -135 deg, 270 deg.
  for (const auto& [p, q] : {std::pair{1, 180},
                             {1, 360},
                             {1, 720},
                             {1, 512},
                             {1, 500},
                             {-1, 2},
                             {-3, 4},
                             {3, 2},
                             {1, 1440}}) {
    const double exact = static_cast<double>(p) / q * std::numbers::pi;
    EXPECT_EQ(slam2d::bag::RecoverAngle(static_cast<float>(exact)), exact) << p << "/" << q;
  }
}

TEST(FloatAngle, OtherAnglesStayAsStored) {
  // Angles that are no fraction p/q of pi with q <= 2880 keep their float value, whatever it
  // is: the result is always within float rounding of the input.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-3.1f, 3.1f);
  int kept = 0;
  for (int i = 0; i < 200; ++i) {
    const float a = u(rng);
    const double r = slam2d::bag::RecoverAngle(a);
    EXPECT_EQ(static_cast<float>(r), a);
    kept += r == static_cast<double>(a);
  }
  EXPECT_GT(kept, 150);  // most random floats are no simple fraction of pi
  EXPECT_EQ(slam2d::bag::RecoverAngle(0.0f), 0.0);
  EXPECT_TRUE(std::isnan(slam2d::bag::RecoverAngle(NAN)));
}

TEST(FloatAngle, RangeLimitsReadAsTheirShortestDecimal) {
  for (const double v : {81.83, 30.0, 0.1, 5.6, 25.0, 0.023, 100.0, 3.14159}) {
    EXPECT_EQ(slam2d::bag::RecoverDecimal(static_cast<float>(v)), v) << v;
  }
  // Any float comes back as a double that rounds to it.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 200.0f);
  for (int i = 0; i < 200; ++i) {
    const float f = u(rng);
    EXPECT_EQ(static_cast<float>(slam2d::bag::RecoverDecimal(f)), f);
  }
}

}  // namespace
