// SPDX-License-Identifier: MIT
// Preconditioned conjugate gradients, and the symmetric product of an upper-triangle CSC matrix.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>

namespace slam2d {

struct PcgOptions {
  int max_iterations = 12;
  /// Converged when |b - A x| <= relative_tolerance * |b| (Euclidean norms). Tight by default:
  /// a residual test does not bound the error along weakly constrained directions (a corridor
  /// closure kept without its axis), where 1e-6 let the pipeline's estimates drift.
  double relative_tolerance = 1e-10;
  /// Stop early (not converged) when, from the third iteration on, the residual's average
  /// reduction per iteration so far predicts more than max_iterations iterations: a poor
  /// preconditioner is then given up after a few iterations rather than all of them.
  bool stop_when_too_slow = true;
};

struct PcgResult {
  int iterations = 0;
  bool converged = false;
  double relative_residual = 0.0;  ///< |b - A x| / |b| at return
};

/// y = A x for a symmetric positive definite A.
using LinearOperator = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& y)>;

/// Solves A x = b by conjugate gradients preconditioned with M (Saad, "Iterative Methods for
/// Sparse Linear Systems", Alg. 9.1), from x = 0. `apply_a` computes A v, `apply_m_inverse`
/// M^-1 r; both must be symmetric positive definite. With M = A (an exact factor) it converges
/// in one iteration; with the factor of a nearby matrix, in a few. `x` is resized to b's size.
PcgResult SolvePcg(const LinearOperator& apply_a, const LinearOperator& apply_m_inverse,
                   const Eigen::VectorXd& b, Eigen::VectorXd& x, const PcgOptions& options = {});

/// y = A x where A is symmetric and `col_ptr`, `row_idx`, `values` hold its upper triangle
/// (diagonal included) in compressed-column form, as NormalEquations keeps H.
void MultiplySymmetricUpper(std::span<const int> col_ptr, std::span<const int> row_idx,
                            std::span<const double> values, const Eigen::VectorXd& x,
                            Eigen::VectorXd& y);

}  // namespace slam2d
