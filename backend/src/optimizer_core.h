// SPDX-License-Identifier: MIT
// Private: the state the optimiser keeps between runs on one graph structure.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/sparse_cholesky.h"

namespace slam2d::detail {

struct RunState;  // one Run's iteration state (optimizer_core.cpp)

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
  /// LM's first lambda: tau, or tau * max diag(H) without Marquardt's scaling.
  double InitialLambda(const OptimizerOptions& options, double tau) const;
  /// Refills H and b at the current poses unless the last step already did (GN), with the
  /// LM damping of the new H.
  void Relinearize(const PoseGraph& graph, const OptimizerOptions& options, RunState& s,
                   IterationStats& st, OptimizationSummary& sum);
  /// Solves (H + lambda D) dx = -b into dx_: by PCG on the reused factor after a small
  /// accepted step, else (or when PCG falls short) by a new factorisation. False when the
  /// factorisation finds H + lambda D not positive definite.
  bool SolveStep(const OptimizerOptions& options, RunState& s, IterationStats& st,
                 OptimizationSummary& sum);
  /// Applies dx_, evaluates the cost there, keeps or undoes the step (LM's gain ratio) and
  /// tests convergence.
  void TakeStep(PoseGraph& graph, const OptimizerOptions& options, RunState& s, IterationStats& st,
                OptimizationSummary& sum);
  /// LM: Nielsen's gain-ratio test of the step to a point of robust cost `next_robust`;
  /// updates lambda and restores the saved poses when it rejects.
  bool AcceptLmStep(PoseGraph& graph, RunState& s, double next_robust);
  /// LM's watchdog phase: keeps the undamped step dx_ (linearising at the new poses, as GN)
  /// while the cost returns below the best point within lm_watchdog_steps, else LeaveWatchdog.
  void TakeWatchdogStep(PoseGraph& graph, const OptimizerOptions& options, RunState& s,
                        IterationStats& st, OptimizationSummary& sum);
  /// Back to the best point of the watchdog phase; LM goes on damped from there.
  void LeaveWatchdog(PoseGraph& graph, RunState& s);

  NormalEquations eq_;
  SparseCholesky chol_;
  FactorMethod method_;
  Eigen::VectorXd dx_, rhs_;
  std::vector<Pose2> saved_;
  std::vector<Pose2> best_;      // LM watchdog: the poses of the lowest cost so far
  std::vector<double> damping_;  // LM: D in (H + lambda D) dx = -b
  bool factor_valid_ = false;    // chol_ holds a factorisation (maybe of earlier values)
  bool exact_factor_ = false;    // the factor is of the undamped H at the current poses
};

}  // namespace slam2d::detail
