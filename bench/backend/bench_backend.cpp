// SPDX-License-Identifier: MIT
// Back-end benchmark: slam2d GN / LM (the default 3x3-block factorisation; GN also on CHOLMOD's
// simplicial LDL^T) against Ceres on the public 2-D pose graphs, same initial guess, same run.
// Prints a Markdown table.
//   slam2d_bench_backend [--repeats N] [--only SUBSTRING] [--data DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "ceres_baseline.h"
#include "slam2d/backend/incremental_optimizer.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/spanning_tree.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/process_memory.h"

namespace {

using namespace slam2d;

struct Dataset {
  const char* file;
  bool spanning_tree;
};

const Dataset kDatasets[] = {
    {"g2o/intel.g2o", false},
    {"carlone/input_INTEL_g2o.g2o", true},
    {"sesync/intel.g2o", false},
    {"carlone/input_M3500_g2o.g2o", false},
    {"vertigo/manhattanOlson3500_Olson.g2o", false},
    {"sesync/city10000.g2o", false},
    {"vertigo/ring.g2o", false},
    {"vertigo/ringCity.g2o", false},
    {"sesync/ais2klinik.g2o.gz", false},
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Run {
  double ms = 0.0;
  double chi2 = 0.0;
  int iterations = 0;
  bool converged = false;
  OptimizationSummary summary;
};

Run RunOurs(const PoseGraph& start, Solver solver, FactorMethod method, int repeats) {
  Run r;
  std::vector<double> times;
  for (int k = -1; k < repeats; ++k) {  // k = -1: an untimed warm-up (heap, caches)
    PoseGraph g = start;
    OptimizerOptions opt;
    opt.solver = solver;
    opt.factor_method = method;
    opt.max_iterations = 500;  // to convergence, as the Ceres baseline (its cap is 500 too)
    const auto t0 = std::chrono::steady_clock::now();
    r.summary = Optimize(g, opt);
    if (k < 0) continue;
    times.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  r.ms = Median(times);
  r.chi2 = r.summary.final_chi2;
  r.iterations = r.summary.iterations;
  r.converged = r.summary.converged;
  return r;
}

Run RunCeres(const PoseGraph& start, int repeats) {
  Run r;
  std::vector<double> times;
  for (int k = -1; k < repeats; ++k) {  // k = -1: an untimed warm-up, as for ours
    PoseGraph g = start;
    const bench::CeresResult c = bench::SolveWithCeres(g);
    if (k < 0) continue;
    times.push_back(c.solve_s * 1e3);
    r.chi2 = Chi2(g);
    r.iterations = c.iterations;
    r.converged = c.converged;
  }
  r.ms = Median(times);
  return r;
}

// Marginals at the optimum, ms (medians): one node's (linearise + factorise + 3 solves), and
// then every node's plus the cross-covariances with that node (IncrementalOptimizer::
// Covariances: the selected inversion of the same factor + 3 solves).
std::pair<double, double> TimeMarginals(const PoseGraph& start, int repeats) {
  PoseGraph g = start;
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  Optimize(g, opt);
  IncrementalOptimizer inc(g, opt);
  const NodeId last = g.nodes().back().id;
  std::vector<double> one, all;
  for (int k = -1; k < repeats; ++k) {
    inc.SetPose(last, inc.pose(last));  // invalidates the cached factor
    const auto t0 = std::chrono::steady_clock::now();
    inc.MarginalCovariance(last);
    const auto t1 = std::chrono::steady_clock::now();
    inc.Covariances(last);
    const auto t2 = std::chrono::steady_clock::now();
    if (k < 0) continue;
    one.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    all.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  return {Median(one), Median(all)};
}

std::string Cell(const Run& r) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.1f ms (%d it, χ² %.6f%s)", r.ms, r.iterations, r.chi2,
                r.converged ? "" : ", not conv.");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  slam2d::RetainFreedMemory();
  int repeats = 5;
  std::string only;
  std::filesystem::path data = SLAM2D_DEFAULT_SHARED_DATA;
  if (const char* env = std::getenv("SLAM2D_SHARED_DATA")) data = env;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--only SUBSTRING] [--data DIR]\n", argv[0]);
      return 2;
    }
  }
  std::printf("| graph | unknowns | nnz(L) | GN | GN on CHOLMOD simplicial | LM | "
              "Ceres (LM, SPARSE_NORMAL_CHOLESKY) | Ceres / GN | Ceres / LM | factor ms: block / "
              "CHOLMOD |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::pair<std::string, OptimizationSummary>> splits;
  std::vector<std::pair<std::string, std::pair<double, double>>> marginals;
  for (const Dataset& d : kDatasets) {
    if (!only.empty() && std::string(d.file).find(only) == std::string::npos) continue;
    const auto path = data / "posegraphs" / d.file;
    if (!std::filesystem::exists(path)) {
      std::printf("| %s | missing | | | | | | | | |\n", d.file);
      continue;
    }
    GraphReadResult read = ReadGraph(path.string());
    if (d.spanning_tree || !read.has_vertices) InitializeSpanningTree(read.graph);
    const Run gn = RunOurs(read.graph, Solver::kGaussNewton, FactorMethod::kAuto, repeats);
    const Run gns = RunOurs(read.graph, Solver::kGaussNewton, FactorMethod::kSimplicial, repeats);
    const Run lm = RunOurs(read.graph, Solver::kLevenbergMarquardt, FactorMethod::kAuto, repeats);
    const Run ce = RunCeres(read.graph, std::max(1, repeats / 2));
    const auto per_factor = [](const Run& r) {
      return r.summary.factor_s * 1e3 / std::max(1, r.summary.factorizations);
    };
    std::printf("| %s%s | %d | %ld | %s | %s | %s | %s | %.1fx | %.1fx | %.2f / %.2f |\n", d.file,
                d.spanning_tree ? " (spanning tree)" : "", gn.summary.dimension,
                gn.summary.factor_nonzeros, Cell(gn).c_str(), Cell(gns).c_str(), Cell(lm).c_str(),
                Cell(ce).c_str(), ce.ms / gn.ms, ce.ms / lm.ms, per_factor(gn), per_factor(gns));
    std::fflush(stdout);
    splits.emplace_back(d.file, gn.summary);
    marginals.emplace_back(d.file, TimeMarginals(read.graph, repeats));
  }
  std::printf("\nPer-iteration split of GN (block factorisation), ms: linearise / assemble / factor / "
              "solve (once per structure: setup = validation + pattern + ordering, analysis = symbolic "
              "factorisation)\n\n");
  for (const auto& [file, s] : splits) {
    std::printf("- %s: setup %.2f, analysis %.2f;", file.c_str(), s.setup_s * 1e3,
                s.analysis_s * 1e3);
    for (const IterationStats& st : s.history) {
      std::printf(" [%d] %.2f/%.2f/%.2f/%.2f", st.iteration, st.linearize_s * 1e3,
                  st.assemble_s * 1e3, st.factor_s * 1e3, st.solve_s * 1e3);
    }
    std::printf("; total %.2f ms\n", s.total_s * 1e3);
  }
  std::printf("\nMarginal covariances at the optimum (block factorisation), ms: one node's "
              "(linearise + factorise + 3 solves) / then every node's and their cross-covariances "
              "with it (selected inversion + 3 solves)\n\n");
  for (const auto& [file, t] : marginals) {
    std::printf("- %s: %.2f / %.2f\n", file.c_str(), t.first, t.second);
  }
  return 0;
}
