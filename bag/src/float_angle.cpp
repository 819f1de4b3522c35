// SPDX-License-Identifier: MIT
#include "float_angle.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace slam2d::bag {

double RecoverAngle(float angle) {
  if (!std::isfinite(angle) || angle == 0.0f) return angle;
  const double turns = static_cast<double>(angle) / std::numbers::pi;
  if (std::abs(turns) > 4.0) return angle;
  for (int q = 1; q <= 2880; ++q) {
    const double p = std::round(turns * q);
    const double candidate = p / q * std::numbers::pi;
    if (static_cast<float>(candidate) == angle) return candidate;
  }
  return angle;
}

double RecoverDecimal(float value) {
  if (!std::isfinite(value)) return value;
  char buf[32];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(value));
    const double d = std::strtod(buf, nullptr);
    if (static_cast<float>(d) == value) return d;
  }
  return value;
}

}  // namespace slam2d::bag
