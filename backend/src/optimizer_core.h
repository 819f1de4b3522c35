// SPDX-License-Identifier: MIT
// Private: the state the optimiser keeps between runs on one graph structure.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/sparse_cholesky.h"

namespace slam2d::detail {

/// Pattern, symbolic factorisation and buffers for one graph structure (node/edge set and
/// fixed set). Rebuilt by the owner when the structure changes; values may change freely.
class OptimizerCore {
 public:
  OptimizerCore(const PoseGraph& graph, const OptimizerOptions& options);
  OptimizationSummary Run(PoseGraph& graph, const OptimizerOptions& options);
  /// 3x3 block of H^-1 of node index i at the graph's current poses (zero when fixed).
  Eigen::Matrix3d Marginal(const PoseGraph& graph, const KernelSet& kernels, std::size_t i);
  /// Every node's marginal and its cross-covariance with node index i (see
  /// IncrementalOptimizer::Covariances).
  MarginalCovariances Covariances(const PoseGraph& graph, const KernelSet& kernels, std::size_t i);
  int analyses() const { return chol_.analyses(); }
  /// Call when poses changed outside Run (invalidates the cached factor for marginals).
  void PosesChanged() { exact_factor_ = false; }

 private:
  bool FactorWithLambda(double lambda);
  /// Factorises the undamped H at the current poses unless the factor already is that.
  void EnsureExactFactor(const PoseGraph& graph, const KernelSet& kernels);
  /// The three columns of H^-1 of the unknowns at offset o (three solves with the factor).
  Eigen::MatrixXd InverseColumns(int o);
  /// Solves (H + lambda D) dx = -b into dx_ by PCG preconditioned with the current factor.
  bool SolveWithReusedFactor(double lambda, const PcgOptions& pcg, int& iterations);
  void UpdateDamping(bool scale_by_diagonal);
  void ApplyStep(PoseGraph& graph, const Eigen::VectorXd& dx, double scale);

  NormalEquations eq_;
  SparseCholesky chol_;
  FactorMethod method_;
  Eigen::VectorXd dx_, rhs_;
  std::vector<Pose2> saved_;
  std::vector<double> damping_;  // LM: D in (H + lambda D) dx = -b
  bool factor_valid_ = false;  // chol_ holds a factorisation (maybe of earlier values)
  bool exact_factor_ = false;  // the factor is of the undamped H at the current poses
};

}  // namespace slam2d::detail
