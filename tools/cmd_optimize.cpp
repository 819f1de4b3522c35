// SPDX-License-Identifier: MIT
// `slam2d optimize IN -o OUT`: sparse pose-graph optimisation of a g2o / TORO / iSAM file.
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/graph_check.h"
#include "slam2d/backend/initial_guess.h"
#include "slam2d/config/enum_names.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"

namespace slam2d::tools {
namespace {

struct OptimizeArgs {
  std::string input;
  std::string output;
  std::string solver{NameOf(OptimizerOptions{}.solver)};
  int max_iterations = 100;
  std::string robust = "none";
  std::string robust_loops;
  std::string init = "auto";
  std::string factor = "auto";
  std::string ordering{ToString(OptimizerOptions{}.ordering)};
  double tolerance = 1e-10;
  double reuse_factor_below = OptimizerOptions{}.reuse_factor_below_step;
  bool anchor_components = false;
};

void PrintGuess(const OptimizeArgs& a, const GraphReadResult& read, InitialGuess init,
                const InitialGuessChoice& guess) {
  const PoseGraph& graph = read.graph;
  std::printf("%s: %s, %zu nodes, %zu edges, initial guess: %s", a.input.c_str(),
              ToString(read.format), graph.numNodes(), graph.numEdges(), ToString(guess.used));
  if (init == InitialGuess::kAuto) {
    std::printf(" (chi2 of LAGO %.6g; of the %s %.6g, largest heading residual %.3f rad)",
                guess.lago_chi2, read.has_vertices ? "file's guess" : "spanning tree",
                guess.given_chi2, guess.given_max_heading_residual);
  }
  std::printf(", %.3f ms", guess.seconds * 1e3);
  if (guess.lago.heading_s > 0.0) {
    std::printf(" (LAGO: %d wrapped edges, %d heading solves %.3f ms, positions %.3f ms)",
                guess.lago.wrapped_edges, guess.lago.wrap_rounds, guess.lago.heading_s * 1e3,
                guess.lago.position_s * 1e3);
  }
  std::printf("\n");
}

void Run(const OptimizeArgs& a) {
  OptimizerOptions opt;
  try {
    opt.solver = ParseEnum<Solver>(a.solver);
  } catch (const Error& e) {
    throw Error(std::string("--solver: ") + e.what());
  }
  if (a.max_iterations < 0) throw Error("--max-iterations must be >= 0");
  opt.max_iterations = a.max_iterations;
  opt.relative_chi2_tolerance = a.tolerance;
  opt.SetAllKernels(ParseRobustKernel(a.robust));
  if (!a.robust_loops.empty()) {
    opt.SetKernel(EdgeKind::kLoopClosure, ParseRobustKernel(a.robust_loops));
  }
  try {
    opt.factor_method = ParseFactorMethod(a.factor);
  } catch (const Error& e) {
    throw Error(std::string("--factor: ") + e.what());
  }
  try {
    opt.ordering = ParseFillOrdering(a.ordering);
  } catch (const Error& e) {
    throw Error(std::string("--ordering: ") + e.what());
  }
  opt.anchor_components = a.anchor_components;
  if (!(a.reuse_factor_below >= 0.0)) throw Error("--reuse-factor-below must be >= 0");
  opt.reuse_factor_below_step = a.reuse_factor_below;
  InitialGuess init = InitialGuess::kAuto;
  try {
    init = ParseInitialGuess(a.init);
  } catch (const Error& e) {
    throw Error(std::string("--init: ") + e.what());
  }

  GraphReadResult read = ReadGraph(a.input);
  PoseGraph& graph = read.graph;
  if (init == InitialGuess::kGiven && !read.has_vertices) {
    throw Error(a.input + " holds edges only; use --init spanning-tree, lago or auto");
  }
  ValidateGraph(graph);  // before LAGO reads the information matrices
  const InitialGuessChoice guess = InitializeGuess(graph, init, read.has_vertices);
  if (!Output().quiet) PrintGuess(a, read, init, guess);
  if (!Output().quiet) {
    std::printf("%4s %16s %12s %6s %11s %8s %9s\n", "iter", "chi2", "lambda", "step", "max|dx|",
                "solve", "time_ms");
    opt.callback = [](const IterationStats& st) {
      const std::string solve = st.factorized ? "factor" : "pcg:" + std::to_string(st.cg_iterations);
      std::printf("%4d %16.6f %12.4g %6s %11.4g %8s %9.3f\n", st.iteration, st.chi2, st.lambda,
                  st.accepted ? "ok" : "reject", st.step_norm, solve.c_str(), st.total_s * 1e3);
      std::fflush(stdout);
    };
  }
  const OptimizationSummary s = Optimize(graph, opt);
  WriteG2o(a.output, graph);
  if (Output().quiet) return;
  std::printf(
      "final chi2 %.6f (initial %.6f), robust cost %.6f, %d iterations (%d factorisations), %s, "
      "%s; total %.3f ms "
      "(analysis %.3f, linearise %.3f, assemble %.3f, factor %.3f, solve %.3f); %d unknowns, "
      "nnz(L) %ld, %s, %s ordering\n",
      s.final_chi2, s.initial_chi2, s.final_cost, s.iterations, s.factorizations,
      s.converged ? "converged" : "not converged", ToString(s.stop_reason), s.total_s * 1e3,
      s.analysis_s * 1e3, s.linearize_s * 1e3, s.assemble_s * 1e3, s.factor_s * 1e3,
      s.solve_s * 1e3, s.dimension, s.factor_nonzeros, s.factorization, ToString(s.ordering));
}

}  // namespace

void RegisterOptimizeCommand(CLI::App& app) {
  auto args = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimize", "Optimise a pose graph (g2o, TORO or iSAM; format auto-detected), write g2o");
  cmd->add_option("input", args->input, "pose-graph file (.g2o, .graph, .txt, optionally .gz)")
      ->required();
  cmd->add_option("-o,--output", args->output, "output g2o file (written atomically)")
      ->required();
  cmd->add_option("--solver", args->solver, "gn (Gauss-Newton) or lm (Levenberg-Marquardt)")
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "iteration cap")
      ->capture_default_str();
  cmd->add_option("--robust", args->robust,
                  "robust kernel for all edges: none, huber, cauchy, dcs, optionally :param")
      ->capture_default_str();
  cmd->add_option("--robust-loops", args->robust_loops,
                  "robust kernel for loop-closure edges only (overrides --robust for them)");
  cmd->add_option("--init", args->init,
                  "initial guess: file, spanning-tree, lago (Carlone et al. 2014: headings, "
                  "then positions, by linear least squares) or auto (the file's guess, or "
                  "the spanning tree's without vertices, unless LAGO's has a lower chi2 or "
                  "an edge's heading residual exceeds pi/2)")
      ->capture_default_str();
  cmd->add_option("--factor", args->factor,
                  "factorisation: auto (block for pose graphs, supernodal for large dense "
                  "factors), block (slam2d's 3x3-block Cholesky), simplicial or supernodal "
                  "(CHOLMOD's)")
      ->capture_default_str();
  cmd->add_option("--ordering", args->ordering,
                  "fill-reducing ordering: amd, metis (nested dissection) or auto (AMD, or "
                  "METIS when it needs fewer flops on a large graph)")
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "stop on a relative chi2 decrease below this")
      ->capture_default_str();
  cmd->add_option("--reuse-factor-below", args->reuse_factor_below,
                  "after a step with max|dx| below this, solve by PCG on the previous factor "
                  "before factorising afresh (0: always factorise)")
      ->capture_default_str();
  cmd->add_flag("--anchor-components", args->anchor_components,
                "fix the first node of each disconnected component instead of failing");
  cmd->callback([args]() { Run(*args); });
}

}  // namespace slam2d::tools
