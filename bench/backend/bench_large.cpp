// SPDX-License-Identifier: MIT
// Large generated graphs: Gauss-Newton on Manhattan worlds of N poses (manhattan_world.h), from
// the odometry guess, from LAGO and from the truth (whose optimum is the reference). Prints a
// Markdown table and the growth exponent of the time per factorisation and to convergence.
//   slam2d_bench_large [--poses 10000,30000,100000] [--inits truth,file,lago] [--seed S]
//                      [--factor auto|block|simplicial|supernodal] [--ordering auto|amd|metis]
//                      [--reuse-factor-below M]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "../common/bench_main.h"
#include "manhattan_world.h"
#include "slam2d/backend/initial_guess.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/core/error.h"

namespace {

using namespace slam2d;

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

struct Row {
  int poses = 0;
  std::string init;
  double guess_s = 0.0;
  OptimizationSummary s;
};

Row RunOne(const bench::ManhattanGraph& m, const std::string& init, OptimizerOptions opt) {
  Row r;
  r.init = init;
  PoseGraph g = m.graph;
  if (init == "truth") {
    for (std::size_t i = 0; i < m.truth.size(); ++i) g.nodes()[i].pose = m.truth[i];
  } else if (init == "lago") {
    const InitialGuessChoice guess = InitializeGuess(g, InitialGuess::kLago, true);
    r.guess_s = guess.seconds;
    std::fprintf(stderr, "LAGO: headings %.3f s (%d solves, %d wrapped edges), positions %.3f s\n",
                 guess.lago.heading_s, guess.lago.wrap_rounds, guess.lago.wrapped_edges,
                 guess.lago.position_s);
  } else if (init != "file") {
    throw Error("--inits: '" + init + "' is not truth, file or lago");
  }
  opt.solver = Solver::kGaussNewton;
  opt.max_iterations = 100;
  r.s = Optimize(g, opt);
  r.poses = static_cast<int>(g.numNodes());
  return r;
}

void PrintRow(const Row& r, double reference_chi2, double peak_mb) {
  const OptimizationSummary& s = r.s;
  const double per_factor = s.factorizations > 0 ? s.factor_s / s.factorizations : 0.0;
  const double gflops = per_factor > 0.0 ? s.factor_flops / per_factor * 1e-9 : 0.0;
  std::printf(
      "| %d | %s | %s, %s | %d | %.3f | %.3f | %.3f | %.3f | %.1f M | %.2f | %.2f | %.6g | "
      "%.6g%s | %.0f |\n",
      r.poses, r.init.c_str(), s.factorization, ToString(s.ordering), s.iterations, r.guess_s + s.total_s, r.guess_s,
      s.iterations > 0 ? (s.total_s - s.setup_s - s.analysis_s) / s.iterations : 0.0, per_factor,
      s.factor_nonzeros * 1e-6, s.factor_flops * 1e-9, gflops, s.final_chi2, reference_chi2,
      s.converged ? "" : " (not conv.)", peak_mb);
  std::fflush(stdout);
}

// Least-squares slope of log(y) against log(x).
double Exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= x.size(), my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

int Main(int argc, char** argv) {
  std::string sizes = "10000,30000,100000", inits = "truth,file,lago";
  std::uint32_t seed = 1;
  OptimizerOptions opt;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--poses") && more)
      sizes = argv[++i];
    else if (!std::strcmp(argv[i], "--inits") && more)
      inits = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && more)
      seed = std::strtoul(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--factor") && more)
      opt.factor_method = ParseFactorMethod(argv[++i]);
    else if (!std::strcmp(argv[i], "--ordering") && more)
      opt.ordering = ParseFillOrdering(argv[++i]);
    else if (!std::strcmp(argv[i], "--reuse-factor-below") && more)
      opt.reuse_factor_below_step = std::strtod(argv[++i], nullptr);
    else {
      std::fprintf(stderr,
                   "usage: %s [--poses N,N..] [--inits truth,file,lago] [--seed S] [--factor "
                   "auto|block|simplicial|supernodal] [--ordering auto|amd|metis] [--reuse-factor-below M]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf(
      "| poses | start | factorisation | GN iterations | total s | guess s | s / iteration | "
      "s / factorisation | nnz(L) | GFlop per factorisation | GFlop/s | final χ² | "
      "χ² from the truth | peak RSS MB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> n, factor_time, lago_total;
  for (const std::string& size : Split(sizes)) {
    bench::ManhattanOptions o;
    o.poses = std::atoi(size.c_str());
    o.seed = seed;
    const bench::ManhattanGraph m = bench::MakeManhattanWorld(o);
    double reference = std::nan("");
    for (const std::string& init : Split(inits)) {
      const Row r = RunOne(m, init, opt);
      if (init == "truth") reference = r.s.final_chi2;
      PrintRow(r, reference, PeakRssMb());
      if (init == "lago" && r.s.factorizations > 0) {
        n.push_back(o.poses);
        factor_time.push_back(r.s.factor_s / r.s.factorizations);
        lago_total.push_back(r.guess_s + r.s.total_s);
      }
    }
  }
  if (n.size() >= 2) {
    std::printf(
        "\ngrowth exponent (time ~ N^k, least squares over the sizes): factorisation "
        "k = %.2f, LAGO + GN to convergence k = %.2f\n",
        Exponent(n, factor_time), Exponent(n, lago_total));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return slam2d::bench::RunBenchMain("slam2d_bench_large", Main, argc, argv);
}
