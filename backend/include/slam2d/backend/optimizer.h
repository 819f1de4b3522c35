// SPDX-License-Identifier: MIT
// Sparse pose-graph optimisation: Gauss-Newton and Levenberg-Marquardt on a sparse Cholesky
// factorisation (slam2d's 3x3-block one by default, CHOLMOD's as an option).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/pcg.h"
#include "slam2d/backend/robust_kernel.h"
#include "slam2d/backend/sparse_cholesky.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d {

enum class Solver { kGaussNewton, kLevenbergMarquardt };

enum class StopReason {
  kRelativeDecrease,  ///< relative decrease of the cost below relative_chi2_tolerance
  kSmallStep,         ///< max |dx| below step_tolerance
  kMaxIterations,
  kNoProgress,        ///< LM: lambda grew past its limit without an accepted step
  kNothingToDo,       ///< no free node or no edge
};
const char* ToString(StopReason reason);

/// One iteration: one linear solve, by a fresh factorisation or by conjugate gradients
/// preconditioned with an earlier factor (cg_iterations > 0). Times in seconds.
struct IterationStats {
  int iteration = 0;
  double chi2 = 0.0;         ///< g2o chi2 (sum e^T Omega e) after the iteration
  double robust_cost = 0.0;  ///< sum rho(e^T Omega e) after the iteration
  double lambda = 0.0;       ///< LM damping used (0 for GN)
  bool accepted = true;      ///< LM: step accepted
  double step_norm = 0.0;    ///< max |dx| of the step
  bool factorized = true;    ///< a numeric factorisation was done in this iteration
  int cg_iterations = 0;     ///< PCG iterations on the reused factor (0: direct solve only)
  double linearize_s = 0.0, assemble_s = 0.0, factor_s = 0.0, solve_s = 0.0, total_s = 0.0;
};

struct OptimizerOptions {
  Solver solver = Solver::kLevenbergMarquardt;
  int max_iterations = 100;
  /// Stop when (F_prev - F) / F < this after an accepted step (F: robust cost).
  double relative_chi2_tolerance = 1e-10;
  /// Stop when the largest component of an accepted step is below this (m / rad).
  double step_tolerance = 1e-9;
  /// LM damping (H + lambda D) dx = -b. With `lm_scale_by_diagonal` D = diag(H) (Marquardt's
  /// scaling, as Ceres does) and the initial lambda is tau; otherwise D = I and the initial
  /// lambda is tau * max diag(H) (Madsen et al. 2004, sec. 3.2). lambda then follows Nielsen's
  /// rule: accepted step (gain ratio rho > 0): lambda *= max(1/3, 1 - (2 rho - 1)^3), nu = 2;
  /// rejected: lambda *= nu, nu *= 2.
  bool lm_scale_by_diagonal = true;
  /// 1e-8: start almost at Gauss-Newton and damp only once a step fails. On the benchmark
  /// graphs 1e-5 doubled the iterations (M3500 14 vs 7) without converging on more graphs.
  double lm_tau = 1e-8;
  /// LM: give up after this many rejected steps in a row.
  int lm_max_rejections = 12;
  /// LM's watchdog (Chamberlain et al., "The watchdog technique for forcing convergence in
  /// algorithms for constrained optimization", Math. Prog. Study 16, 1982): LM first takes
  /// undamped (Gauss-Newton) steps and keeps them even when the cost rises, as long as one
  /// of `lm_watchdog_steps` steps in a row brings it below the best point so far. Otherwise
  /// it returns to that best point and goes on damped (Nielsen's rule below, lambda from
  /// `lm_watchdog_tau`), never returning a point worse than the best it visited. 0: damped
  /// from the start with lm_tau (plain LM). Why: from an odometry guess the first GN steps
  /// often raise chi2 on their way to the optimum (Carlone's INTEL: 5.1e6 -> 1.6e8 -> 9.7e6
  /// -> 3.8e4 -> 215.8 in 8 steps); a monotone LM rejects them and then crawls along the
  /// valley (593 iterations; Ceres' trust region, 252).
  int lm_watchdog_steps = 5;
  /// The damping after the watchdog gave up: lambda = lm_watchdog_tau (Marquardt's scaling)
  /// or lm_watchdog_tau * max diag(H), as lm_tau; 1e-4 is Ceres' initial trust region
  /// (radius 1e4). Starting there instead of at lm_tau saves the 5-6 rejected steps that
  /// would raise lambda from 1e-8 to where a step is accepted.
  double lm_watchdog_tau = 1e-4;
  /// Robust kernel per EdgeKind (index static_cast<int>(kind)); kNone by default.
  KernelSet kernels{};
  FactorMethod factor_method = FactorMethod::kAuto;
  /// The fill-reducing ordering (sparse_cholesky.h): AMD, METIS's nested dissection, or
  /// whichever needs fewer flops on large graphs.
  FillOrdering ordering = FillOrdering::kAuto;
  /// Factor reuse: once the last accepted step's largest component is below this (m / rad),
  /// the poses barely move and H barely changes, so the next system (H + lambda D) dx = -b is
  /// first solved by conjugate gradients preconditioned with the previous factorisation: a few
  /// triangular solves instead of a numeric factorisation. When PCG does not reach
  /// `pcg.relative_tolerance` within `pcg.max_iterations`, H is factorised afresh as usual.
  /// Converged poses are the same (the stopping tests are unchanged); 0 disables reuse.
  double reuse_factor_below_step = 0.1;
  /// ... and only once a factorisation costs at least this many multiply-adds. Below it, a
  /// 3x3-block factorisation costs about as much as 4-6 triangular solves, and PCG's 5-6
  /// iterations (a solve and a product with H each) cost more (GN totals with reuse at 0.1
  /// against none: M3500 36.3 vs 34.8 ms, ais2klinik 111 vs 105, ringCity 20.6 vs 19.0;
  /// city10000 192 vs 203). From 1e9 (graphs of about 30,000 poses and more) a factorisation
  /// takes 0.1 s and more, and reuse saves it: GN on a generated 100,000-pose graph from the
  /// truth 10.3 -> 6.2 s (bench/RESULTS.md, section 7).
  double reuse_factor_min_flops = 1e9;
  PcgOptions pcg{};
  /// See ChooseFixedNodes: fix the first node of every component that has no fixed node
  /// instead of failing.
  bool anchor_components = false;
  /// Called after every iteration.
  std::function<void(const IterationStats&)> callback{};

  void SetKernel(EdgeKind kind, RobustKernel kernel) { kernels[static_cast<int>(kind)] = kernel; }
  void SetAllKernels(RobustKernel kernel) { kernels.fill(kernel); }
};

struct OptimizationSummary {
  double initial_chi2 = 0.0, final_chi2 = 0.0;
  double initial_cost = 0.0, final_cost = 0.0;  ///< robust costs (= chi2 without kernels)
  int iterations = 0;
  int factorizations = 0;          ///< numeric factorisations (iterations - reused ones)
  int cg_iterations = 0;           ///< total PCG iterations on reused factors
  bool converged = false;
  StopReason stop_reason = StopReason::kMaxIterations;
  int dimension = 0;               ///< number of unknowns
  long factor_nonzeros = 0;        ///< nnz(L)
  double factor_flops = 0.0;       ///< multiply-adds per factorisation (SparseCholesky)
  bool supernodal = false;
  const char* factorization = "";  ///< SparseCholesky::method_name()
  FillOrdering ordering = FillOrdering::kAmd;  ///< the ordering taken
  bool reused_analysis = false;    ///< the symbolic factorisation was reused from before
  /// setup_s: validation, sparsity pattern and fill-reducing ordering (once per structure);
  /// analysis_s: the symbolic factorisation (once per structure). total_s includes both.
  double setup_s = 0.0;
  double analysis_s = 0.0, linearize_s = 0.0, assemble_s = 0.0, factor_s = 0.0, solve_s = 0.0;
  double total_s = 0.0;
  std::vector<IterationStats> history;
};

/// Marginal covariances of a graph's nodes at one estimate, by node index (PoseGraph order);
/// zero blocks for fixed nodes. Units m^2, m rad, rad^2 ([x, y, theta], world frame).
struct MarginalCovariances {
  std::vector<Eigen::Matrix3d> diagonal;   ///< Sigma_kk
  std::vector<Eigen::Matrix3d> with_node;  ///< Sigma_k,i: rows of node k, columns of node i
};

/// Minimises F(x) = sum rho(e_ij^T Omega_ij e_ij) over the free nodes of `graph` (Grisetti
/// et al. 2010), updating the poses in place (x <- x + dx, angles wrapped). Validates the
/// graph first (ValidateGraph) and fixes the gauge with ChooseFixedNodes; throws
/// slam2d::Error on bad graphs. GN: x += dx with H dx = -b. LM: (H + lambda D) dx = -b, lambda
/// adapted on the gain ratio with Nielsen's rule, after a watchdog phase of undamped steps
/// (OptimizerOptions::lm_watchdog_steps).
OptimizationSummary Optimize(PoseGraph& graph, const OptimizerOptions& options = {});

}  // namespace slam2d
