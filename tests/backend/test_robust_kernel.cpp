// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>

#include "slam2d/backend/robust_kernel.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

// The IRLS weight must be the derivative of the cost: compare with central differences.
TEST(RobustKernel, WeightIsDerivativeOfCost) {
  for (RobustKernelType type : {RobustKernelType::kNone, RobustKernelType::kHuber,
                                RobustKernelType::kCauchy}) {
    const RobustKernel k{type, 1.5};
    for (double s : {0.01, 0.5, 1.0, 2.0, 3.0, 10.0, 100.0}) {
      const double h = 1e-6 * (1.0 + s);
      const double numeric =
          (EvaluateKernel(k, s + h).cost - EvaluateKernel(k, s - h).cost) / (2 * h);
      EXPECT_NEAR(EvaluateKernel(k, s).weight, numeric, 1e-6) << ToString(k) << " s=" << s;
    }
  }
}

TEST(RobustKernel, KnownValues) {
  EXPECT_DOUBLE_EQ(EvaluateKernel({RobustKernelType::kHuber, 2.0}, 3.0).cost, 3.0);
  EXPECT_DOUBLE_EQ(EvaluateKernel({RobustKernelType::kHuber, 2.0}, 16.0).cost, 2 * 2 * 4 - 4);
  EXPECT_DOUBLE_EQ(EvaluateKernel({RobustKernelType::kCauchy, 1.0}, 1.0).cost, std::log(2.0));
  // DCS: inliers untouched, an outlier with s = 9 Phi scaled by (2 Phi / (Phi + s))^2 = 0.04.
  EXPECT_DOUBLE_EQ(EvaluateKernel({RobustKernelType::kDcs, 1.0}, 0.5).weight, 1.0);
  EXPECT_NEAR(EvaluateKernel({RobustKernelType::kDcs, 1.0}, 9.0).weight, 0.04, 1e-15);
}

TEST(RobustKernel, Parse) {
  EXPECT_EQ(ParseRobustKernel("huber").type, RobustKernelType::kHuber);
  EXPECT_DOUBLE_EQ(ParseRobustKernel("dcs:2.5").param, 2.5);
  EXPECT_EQ(ParseRobustKernel("none").type, RobustKernelType::kNone);
  EXPECT_THROW(ParseRobustKernel("tukey"), Error);
  EXPECT_THROW(ParseRobustKernel("cauchy:-1"), Error);
  EXPECT_THROW(ParseRobustKernel("cauchy:abc"), Error);
  EXPECT_THROW(ParseRobustKernel("huber:"), Error);
}

}  // namespace
}  // namespace slam2d
