// SPDX-License-Identifier: MIT
#include "slam2d/backend/pcg.h"

#include <cmath>

namespace slam2d {

PcgResult SolvePcg(const LinearOperator& apply_a, const LinearOperator& apply_m_inverse,
                   const Eigen::VectorXd& b, Eigen::VectorXd& x, const PcgOptions& options) {
  PcgResult result;
  x.setZero(b.size());
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    result.converged = true;
    return result;
  }
  const double target = options.relative_tolerance * b_norm;
  Eigen::VectorXd r = b, z(b.size()), p(b.size()), ap(b.size());
  apply_m_inverse(r, z);
  p = z;
  double rz = r.dot(z);
  for (int k = 1; k <= options.max_iterations; ++k) {
    apply_a(p, ap);
    const double pap = p.dot(ap);
    if (!(pap > 0.0) || !std::isfinite(rz)) break;  // not positive definite, or broke down
    const double alpha = rz / pap;
    x += alpha * p;
    r -= alpha * ap;
    result.iterations = k;
    const double r_norm = r.norm();
    result.relative_residual = r_norm / b_norm;
    if (r_norm <= target) {
      result.converged = true;
      break;
    }
    if (options.stop_when_too_slow && k >= 3 && r_norm < b_norm) {
      // Linear convergence at the observed rate reaches the target after this many steps.
      const double predicted = k * std::log(options.relative_tolerance) / std::log(r_norm / b_norm);
      if (predicted > options.max_iterations) break;
    }
    apply_m_inverse(r, z);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  return result;
}

void MultiplySymmetricUpper(std::span<const int> col_ptr, std::span<const int> row_idx,
                            std::span<const double> values, const Eigen::VectorXd& x,
                            Eigen::VectorXd& y) {
  const Eigen::Index n = x.size();
  y.setZero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double xj = x[j];
    double yj = 0.0;
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      const int i = row_idx[k];
      const double v = values[k];
      if (i == j) {
        yj += v * xj;
      } else {  // A(i, j) = A(j, i) = v, i < j
        y[i] += v * xj;
        yj += v * x[i];
      }
    }
    y[j] += yj;
  }
}

}  // namespace slam2d
