// SPDX-License-Identifier: MIT
// The Ceres baseline of the back-end benchmark (Ceres headers stay in ceres_baseline.cpp).
#pragma once

#include "slam2d/core/pose_graph.h"

namespace slam2d::bench {

struct CeresResult {
  double chi2 = 0.0;      ///< sum e^T Omega e at the solution (= 2 x Ceres' cost)
  double solve_s = 0.0;   ///< wall time of ceres::Solve
  int iterations = 0;
  bool converged = false;
};

/// Minimises g2o's objective with Ceres (Levenberg-Marquardt trust region,
/// SPARSE_NORMAL_CHOLESKY on SuiteSparse, one thread): residual L^T e with
/// e = t2v(Z^-1 X_i^-1 X_j) and Omega = L L^T, the graph's fixed nodes (or the first) constant.
/// Tolerances are tight so it reaches the same chi2 as slam2d. Updates the poses in place.
CeresResult SolveWithCeres(PoseGraph& graph);

}  // namespace slam2d::bench
