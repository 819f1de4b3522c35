// SPDX-License-Identifier: MIT
#include "slam2d/backend/robust_kernel.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "slam2d/core/error.h"

namespace slam2d {

KernelValue EvaluateKernel(const RobustKernel& kernel, double s) {
  const double p = kernel.param;
  switch (kernel.type) {
    case RobustKernelType::kNone:
      return {s, 1.0};
    case RobustKernelType::kHuber: {
      const double d2 = p * p;
      if (s <= d2) return {s, 1.0};
      const double r = std::sqrt(s);
      return {2.0 * p * r - d2, p / r};
    }
    case RobustKernelType::kCauchy: {
      const double c2 = p * p;
      return {c2 * std::log1p(s / c2), 1.0 / (1.0 + s / c2)};
    }
    case RobustKernelType::kDcs: {
      const double scale = 2.0 * p / (p + s);
      if (scale >= 1.0) return {s, 1.0};
      return {scale * scale * s, scale * scale};
    }
  }
  return {s, 1.0};
}

RobustKernel ParseRobustKernel(std::string_view text) {
  const std::size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  RobustKernel k;
  if (name == "none") {
    k.type = RobustKernelType::kNone;
  } else if (name == "huber") {
    k = {RobustKernelType::kHuber, 1.345};
  } else if (name == "cauchy") {
    k = {RobustKernelType::kCauchy, 1.0};
  } else if (name == "dcs") {
    k = {RobustKernelType::kDcs, 1.0};
  } else {
    throw Error("unknown robust kernel '" + std::string(text) +
                "' (expected none, huber, cauchy or dcs, optionally with :param)");
  }
  if (colon != std::string_view::npos) {
    const std::string value(text.substr(colon + 1));
    char* end = nullptr;
    const double p = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(p) || p <= 0.0) {
      throw Error("bad robust kernel parameter '" + value + "' in '" + std::string(text) +
                  "' (expected a positive number)");
    }
    k.param = p;
  }
  return k;
}

std::string ToString(const RobustKernel& kernel) {
  std::ostringstream os;
  switch (kernel.type) {
    case RobustKernelType::kNone:
      return "none";
    case RobustKernelType::kHuber:
      os << "huber:";
      break;
    case RobustKernelType::kCauchy:
      os << "cauchy:";
      break;
    case RobustKernelType::kDcs:
      os << "dcs:";
      break;
  }
  os << kernel.param;
  return os.str();
}

}  // namespace slam2d
