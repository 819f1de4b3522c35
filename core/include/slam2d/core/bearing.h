// SPDX-License-Identifier: MIT
// A fast atan2 with a stated error bound, for code that needs a bearing's beam index many
// times per scan and can fall back to std::atan2 where the bound leaves the answer in doubt.
#pragma once

#include <cmath>
#include <numbers>

namespace slam2d {

/// Largest difference between FastAtan2 and std::atan2 (rad) for finite (y, x) not both 0.
/// The series below is truncated after z^15 with |z| <= tan(pi / 12): the first term left
/// out is below 0.268^17 / 17 = 1.1e-11; the rest is rounding.
inline constexpr double kFastAtan2MaxError = 1e-10;

/// atan2(y, x) in [-pi, pi], within kFastAtan2MaxError; NaN at the origin and for NaN input.
/// The octant's ratio z in [0, 1] is brought within tan(pi / 12) of 0 by
/// atan z = pi / 6 + atan((sqrt(3) z - 1) / (sqrt(3) + z)), then the Taylor series is summed.
inline double FastAtan2(double y, double x) {
  constexpr double kPi = std::numbers::pi, kSqrt3 = std::numbers::sqrt3;
  constexpr double kTanPi12 = 0.2679491924311227;  // 2 - sqrt(3)
  const double ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;
  double z = steep ? ax / ay : ay / ax;
  double base = 0.0;
  if (z > kTanPi12) {
    z = (kSqrt3 * z - 1.0) / (kSqrt3 + z);
    base = kPi / 6.0;
  }
  const double z2 = z * z;
  double a = -1.0 / 15.0;
  a = a * z2 + 1.0 / 13.0;
  a = a * z2 - 1.0 / 11.0;
  a = a * z2 + 1.0 / 9.0;
  a = a * z2 - 1.0 / 7.0;
  a = a * z2 + 1.0 / 5.0;
  a = a * z2 - 1.0 / 3.0;
  a = base + z + z * z2 * a;
  if (steep) a = kPi / 2.0 - a;
  if (std::signbit(x)) a = kPi - a;
  return std::signbit(y) ? -a : a;
}

}  // namespace slam2d
