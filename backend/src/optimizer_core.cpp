// SPDX-License-Identifier: MIT
#include "optimizer_core.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "slam2d/backend/graph_check.h"
#include "slam2d/backend/se2_error.h"
#include "slam2d/core/error.h"

namespace slam2d::detail {

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Cost {
  double chi2 = 0.0;
  double robust = 0.0;
};

Cost Evaluate(const PoseGraph& graph, const KernelSet& kernels, const std::vector<Node>& nodes,
              const std::vector<int>& ends) {
  Cost c;
  const auto& edges = graph.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Edge& edge = edges[e];
    const Eigen::Vector3d err =
        EdgeError(nodes[ends[2 * e]].pose, nodes[ends[2 * e + 1]].pose, edge.measurement);
    const double s = err.dot(edge.information * err);
    c.chi2 += s;
    c.robust += EvaluateKernel(kernels[static_cast<int>(edge.kind)], s).cost;
  }
  return c;
}

std::vector<int> EdgeEnds(const PoseGraph& graph) {
  std::vector<int> ends(2 * graph.numEdges());
  for (std::size_t e = 0; e < graph.numEdges(); ++e) {
    ends[2 * e] = static_cast<int>(graph.IndexOf(graph.edges()[e].from));
    ends[2 * e + 1] = static_cast<int>(graph.IndexOf(graph.edges()[e].to));
  }
  return ends;
}

/// Stops the run when the accepted step is small or the relative cost change `rel` flat.
void TestConvergence(const OptimizerOptions& options, const IterationStats& st, double rel,
                     OptimizationSummary& sum) {
  const bool small_step = st.step_norm < options.step_tolerance;
  const bool flat = rel < options.relative_chi2_tolerance &&
                    (st.accepted ? rel >= 0.0 : -rel < options.relative_chi2_tolerance);
  if (small_step || flat) {
    sum.converged = true;
    sum.stop_reason = small_step ? StopReason::kSmallStep : StopReason::kRelativeDecrease;
  }
}

}  // namespace

struct RunState {
  bool lm = false;
  std::vector<int> ends;  // node indices of edge e's ends at 2e, 2e + 1
  NormalEquations::FillStats fill;
  Cost cost;
  double lambda = 0.0, nu = 2.0;
  bool need_fill = false;
  bool prefilled = false;  // `fill` already holds H and b at the current poses
  int rejections = 0;
  double last_accepted_step = std::numeric_limits<double>::infinity();
  bool watchdog = false;       // LM: undamped steps, checked against `best` (see options)
  int above_best = 0;          // watchdog: steps in a row kept above the best cost
  Cost best;                   // watchdog: the lowest cost so far (its poses: best_)
  bool start_damping = false;  // the watchdog gave up: set lambda at the next linearisation
};

namespace {

/// H + lambda D is not positive definite: Gauss-Newton cannot go on; LM raises lambda and
/// records a rejected iteration.
void RejectIndefiniteSystem(RunState& s, IterationStats& st) {
  if (!s.lm) {
    throw Error(
        "Gauss-Newton: H is not positive definite (under-constrained graph or"
        " degenerate information); try Levenberg-Marquardt");
  }
  s.lambda *= s.nu;
  s.nu *= 2.0;
  st.accepted = false;
  st.chi2 = s.cost.chi2;
  st.robust_cost = s.cost.robust;
  st.step_norm = 0.0;
}

}  // namespace

OptimizerCore::OptimizerCore(const PoseGraph& graph, const OptimizerOptions& options)
    : eq_(graph, ChooseFixedNodes(graph, options.anchor_components)),
      chol_(options.factor_method, options.ordering),
      method_(options.factor_method) {
  chol_.SetPattern(eq_.dimension(), eq_.col_ptr(), eq_.row_idx(), 3);
  dx_ = Eigen::VectorXd::Zero(eq_.dimension());
  rhs_ = Eigen::VectorXd::Zero(eq_.dimension());
}

bool OptimizerCore::FactorWithLambda(double lambda) {
  const std::span<double> v = chol_.values();
  std::copy(eq_.values().begin(), eq_.values().end(), v.begin());
  if (lambda != 0.0) {
    for (std::size_t k = 0; k < eq_.diagonal().size(); ++k)
      v[eq_.diagonal()[k]] += lambda * damping_[k];
  }
  return chol_.Factorize();
}

bool OptimizerCore::SolveWithReusedFactor(double lambda, const PcgOptions& pcg, int& iterations) {
  const auto apply_h = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    MultiplySymmetricUpper(eq_.col_ptr(), eq_.row_idx(), eq_.values(), x, y);
    if (lambda != 0.0)
      y += lambda * (Eigen::Map<const Eigen::VectorXd>(damping_.data(),
                                                       static_cast<Eigen::Index>(damping_.size()))
                         .cwiseProduct(x));
  };
  const auto apply_factor_inverse = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    z.resize(r.size());
    chol_.Solve({r.data(), static_cast<std::size_t>(r.size())},
                {z.data(), static_cast<std::size_t>(z.size())});
  };
  rhs_ = -eq_.b();
  const PcgResult r = SolvePcg(apply_h, apply_factor_inverse, rhs_, dx_, pcg);
  iterations = r.iterations;
  return r.converged && dx_.allFinite();
}

void OptimizerCore::UpdateDamping(bool scale_by_diagonal) {
  damping_.resize(eq_.diagonal().size());
  for (std::size_t k = 0; k < damping_.size(); ++k) {
    damping_[k] = scale_by_diagonal ? std::max(eq_.values()[eq_.diagonal()[k]], 1e-6) : 1.0;
  }
}

void OptimizerCore::ApplyStep(PoseGraph& graph, const Eigen::VectorXd& dx, double scale) {
  auto& nodes = graph.nodes();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int o = eq_.OffsetOf(i);
    if (o < 0) continue;
    const Pose2& p = nodes[i].pose;
    nodes[i].pose =
        Pose2(p.x() + scale * dx[o], p.y() + scale * dx[o + 1], p.theta() + scale * dx[o + 2]);
  }
}

OptimizationSummary OptimizerCore::Run(PoseGraph& graph, const OptimizerOptions& options) {
  const auto t_start = Clock::now();
  OptimizationSummary sum;
  sum.dimension = eq_.dimension();
  sum.reused_analysis = chol_.analyses() > 0;
  RunState s;
  s.lm = options.solver == Solver::kLevenbergMarquardt;
  s.ends = EdgeEnds(graph);
  s.fill = eq_.Fill(graph, options.kernels);
  sum.linearize_s += s.fill.linearize_s;
  sum.assemble_s += s.fill.assemble_s;
  sum.initial_chi2 = sum.final_chi2 = s.fill.chi2;
  sum.initial_cost = sum.final_cost = s.fill.robust_cost;
  exact_factor_ = false;
  if (eq_.dimension() == 0 || graph.numEdges() == 0) {
    sum.converged = true;
    sum.stop_reason = StopReason::kNothingToDo;
    sum.total_s = Since(t_start);
    return sum;
  }

  s.cost = {s.fill.chi2, s.fill.robust_cost};
  UpdateDamping(s.lm && options.lm_scale_by_diagonal);
  if (s.lm) s.lambda = InitialLambda(options, options.lm_tau);
  s.watchdog = s.lm && options.lm_watchdog_steps > 0;
  if (s.watchdog) {
    s.best = s.cost;
    best_.assign(graph.nodes().size(), Pose2());
    for (std::size_t i = 0; i < best_.size(); ++i) best_[i] = graph.nodes()[i].pose;
  }
  factor_valid_ = false;  // the values changed since any earlier factorisation
  sum.stop_reason = StopReason::kMaxIterations;
  IterationStats st;
  st.linearize_s = s.fill.linearize_s;
  st.assemble_s = s.fill.assemble_s;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const auto t_iter = Clock::now();
    st.iteration = it;
    if (s.need_fill || s.prefilled) Relinearize(graph, options, s, st, sum);
    st.lambda = s.lm && !s.watchdog ? s.lambda : 0.0;
    const bool ok = SolveStep(options, s, st, sum);
    if (ok && s.watchdog) {
      TakeWatchdogStep(graph, options, s, st, sum);
    } else if (ok) {
      TakeStep(graph, options, s, st, sum);
    } else if (s.watchdog) {
      LeaveWatchdog(graph, s);
      st.accepted = false;
      st.chi2 = s.cost.chi2;
      st.robust_cost = s.cost.robust;
      st.step_norm = 0.0;
    } else {
      RejectIndefiniteSystem(s, st);
    }
    if (!st.accepted && !sum.converged) {
      if (!ok) ++s.rejections;
      if (s.rejections >= options.lm_max_rejections) sum.stop_reason = StopReason::kNoProgress;
    }
    st.total_s = Since(t_iter) + (it == 1 ? sum.linearize_s + sum.assemble_s : 0.0);
    sum.iterations = it;
    sum.history.push_back(st);
    if (options.callback) options.callback(st);
    if (sum.converged || sum.stop_reason == StopReason::kNoProgress) break;
  }
  if (s.prefilled) {  // the last step's linearisation, never used by a solve
    sum.linearize_s += s.fill.linearize_s;
    sum.assemble_s += s.fill.assemble_s;
  }
  if (s.watchdog && s.above_best > 0) LeaveWatchdog(graph, s);  // never end above the best
  sum.final_chi2 = s.cost.chi2;
  sum.final_cost = s.cost.robust;
  sum.factor_nonzeros = chol_.factor_nonzeros();
  sum.factor_flops = chol_.factor_flops();
  sum.supernodal = chol_.supernodal();
  sum.factorization = chol_.method_name();
  sum.ordering = chol_.ordering();
  sum.total_s = Since(t_start);
  return sum;
}

double OptimizerCore::InitialLambda(const OptimizerOptions& options, double tau) const {
  double max_diag = 0.0;
  for (int d : eq_.diagonal()) max_diag = std::max(max_diag, eq_.values()[d]);
  return options.lm_scale_by_diagonal ? tau : tau * max_diag;
}

void OptimizerCore::Relinearize(const PoseGraph& graph, const OptimizerOptions& options,
                                RunState& s, IterationStats& st, OptimizationSummary& sum) {
  if (s.need_fill) s.fill = eq_.Fill(graph, options.kernels);
  st.linearize_s = s.fill.linearize_s;
  st.assemble_s = s.fill.assemble_s;
  sum.linearize_s += s.fill.linearize_s;
  sum.assemble_s += s.fill.assemble_s;
  s.need_fill = s.prefilled = false;
  UpdateDamping(s.lm && options.lm_scale_by_diagonal);
  if (s.start_damping) {
    s.lambda = InitialLambda(options, options.lm_watchdog_tau);
    s.nu = 2.0;
    s.start_damping = false;
  }
}

bool OptimizerCore::SolveStep(const OptimizerOptions& options, RunState& s, IterationStats& st,
                              OptimizationSummary& sum) {
  const double lambda = s.lm && !s.watchdog ? s.lambda : 0.0;
  auto t = Clock::now();
  st.solve_s = st.factor_s = 0.0;
  st.cg_iterations = 0;
  // A reused factor is only a preconditioner: PCG solves the current system to tolerance.
  bool solved = false;
  if (factor_valid_ && s.last_accepted_step < options.reuse_factor_below_step &&
      chol_.factor_flops() >= options.reuse_factor_min_flops) {
    solved = SolveWithReusedFactor(lambda, options.pcg, st.cg_iterations);
    st.solve_s = Since(t);
    sum.solve_s += st.solve_s;
    sum.cg_iterations += st.cg_iterations;
  }
  st.factorized = !solved;
  if (solved) return true;
  t = Clock::now();
  const int analyses_before = chol_.analyses();
  factor_valid_ = FactorWithLambda(lambda);
  st.factor_s = Since(t);
  if (chol_.analyses() != analyses_before) {
    sum.analysis_s += chol_.analysis_seconds();
    st.factor_s -= chol_.analysis_seconds();
  }
  sum.factor_s += st.factor_s;
  ++sum.factorizations;
  if (!factor_valid_) return false;
  t = Clock::now();
  rhs_ = -eq_.b();
  chol_.Solve({rhs_.data(), static_cast<std::size_t>(rhs_.size())},
              {dx_.data(), static_cast<std::size_t>(dx_.size())});
  const double direct_s = Since(t);
  st.solve_s += direct_s;  // after any PCG attempt that fell short
  sum.solve_s += direct_s;
  return true;
}

void OptimizerCore::TakeStep(PoseGraph& graph, const OptimizerOptions& options, RunState& s,
                             IterationStats& st, OptimizationSummary& sum) {
  st.step_norm = dx_.cwiseAbs().maxCoeff();
  if (!std::isfinite(st.step_norm)) throw Error("the linear solve produced a non-finite step");
  saved_.resize(graph.numNodes());
  for (std::size_t i = 0; i < graph.numNodes(); ++i) saved_[i] = graph.nodes()[i].pose;
  ApplyStep(graph, dx_, 1.0);
  // Gauss-Newton keeps every step, so it linearises at the new poses right away: that
  // gives the new cost too, without a separate pass over the edges. LM may reject.
  Cost next;
  if (s.lm) {
    next = Evaluate(graph, options.kernels, graph.nodes(), s.ends);
  } else {
    s.fill = eq_.Fill(graph, options.kernels);
    s.prefilled = true;
    next = {s.fill.chi2, s.fill.robust_cost};
  }
  const bool accept = s.lm ? AcceptLmStep(graph, s, next.robust) : true;
  const double rel = (s.cost.robust - next.robust) / std::max(next.robust, 1e-300);
  st.accepted = accept;
  if (accept) {
    s.cost = next;
    s.need_fill = !s.prefilled;
    s.rejections = 0;
    s.last_accepted_step = st.step_norm;
  } else {
    ++s.rejections;
  }
  st.chi2 = s.cost.chi2;
  st.robust_cost = s.cost.robust;
  TestConvergence(options, st, rel, sum);
}

void OptimizerCore::TakeWatchdogStep(PoseGraph& graph, const OptimizerOptions& options, RunState& s,
                                     IterationStats& st, OptimizationSummary& sum) {
  st.step_norm = dx_.cwiseAbs().maxCoeff();
  if (!std::isfinite(st.step_norm)) throw Error("the linear solve produced a non-finite step");
  ApplyStep(graph, dx_, 1.0);
  s.fill = eq_.Fill(graph, options.kernels);  // as GN: the cost and the next system at once
  s.prefilled = true;
  const Cost next{s.fill.chi2, s.fill.robust_cost};
  st.accepted = std::isfinite(next.robust);
  if (st.accepted && next.robust < s.best.robust) {
    const double rel = (s.best.robust - next.robust) / std::max(next.robust, 1e-300);
    s.best = s.cost = next;
    for (std::size_t i = 0; i < best_.size(); ++i) best_[i] = graph.nodes()[i].pose;
    s.above_best = 0;
    s.last_accepted_step = st.step_norm;
    TestConvergence(options, st, rel, sum);
  } else if (st.accepted && s.above_best + 1 < options.lm_watchdog_steps) {
    s.cost = next;  // kept on trial: a later step may still land below the best
    ++s.above_best;
    s.last_accepted_step = st.step_norm;
    // Level with the best within rounding: converged (Run ends at the best point).
    IterationStats level = st;
    level.accepted = false;
    TestConvergence(options, level, (s.best.robust - next.robust) / next.robust, sum);
  } else {
    st.accepted = false;
    sum.linearize_s += s.fill.linearize_s;  // a linearisation no solve will use
    sum.assemble_s += s.fill.assemble_s;
    LeaveWatchdog(graph, s);
  }
  st.chi2 = s.cost.chi2;
  st.robust_cost = s.cost.robust;
}

void OptimizerCore::LeaveWatchdog(PoseGraph& graph, RunState& s) {
  for (std::size_t i = 0; i < best_.size(); ++i) graph.nodes()[i].pose = best_[i];
  s.cost = s.best;
  s.watchdog = false;
  s.above_best = 0;
  s.prefilled = false;
  s.need_fill = s.start_damping = true;
  s.last_accepted_step = std::numeric_limits<double>::infinity();
}

bool OptimizerCore::AcceptLmStep(PoseGraph& graph, RunState& s, double next_robust) {
  double predicted = -dx_.dot(eq_.b());
  for (int k = 0; k < dx_.size(); ++k) predicted += s.lambda * damping_[k] * dx_[k] * dx_[k];
  const double rho = (s.cost.robust - next_robust) / predicted;
  const bool accept = std::isfinite(next_robust) && predicted > 0.0 && rho > 0.0;
  if (accept) {
    s.lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
    s.nu = 2.0;
  } else {
    for (std::size_t i = 0; i < graph.numNodes(); ++i) graph.nodes()[i].pose = saved_[i];
    s.lambda *= s.nu;
    s.nu *= 2.0;
  }
  return accept;
}

}  // namespace slam2d::detail
