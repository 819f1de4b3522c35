// SPDX-License-Identifier: MIT
// Robust kernels applied to an edge's squared Mahalanobis error s = e^T Omega e.
#pragma once

#include <string>
#include <string_view>

namespace slam2d {

enum class RobustKernelType { kNone, kHuber, kCauchy, kDcs };

/// A robust kernel rho(s) of s = e^T Omega e. `param` is Huber's delta (in units of the
/// whitened error, so the switch is at s = delta^2), Cauchy's c (rho = c^2 log(1 + s / c^2)),
/// or DCS's Phi (Agarwal et al. 2013, "Robust map optimization using dynamic covariance
/// scaling": scale = min(1, 2 Phi / (Phi + s)), rho = scale^2 s).
struct RobustKernel {
  RobustKernelType type = RobustKernelType::kNone;
  double param = 1.0;
};

/// rho(s) and the IRLS weight w = rho'(s) that multiplies Omega in the normal equations.
struct KernelValue {
  double cost = 0.0;
  double weight = 1.0;
};

/// Evaluates a kernel at s >= 0.
KernelValue EvaluateKernel(const RobustKernel& kernel, double s);

/// Parses "none", "huber", "cauchy", "dcs", optionally with ":param" (e.g. "dcs:1.5");
/// default params: huber 1.345, cauchy 1, dcs 1. Throws slam2d::Error on anything else or a
/// non-positive / non-finite param.
RobustKernel ParseRobustKernel(std::string_view text);

std::string ToString(const RobustKernel& kernel);

}  // namespace slam2d
