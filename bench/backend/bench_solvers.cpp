// SPDX-License-Identifier: MIT
// Every shared 2-D pose graph x (Gauss-Newton, Levenberg-Marquardt) x (the file's guess, LAGO):
// iterations, time (median of the repeats; the guess's construction included) and the final
// chi2 against the reference of ../shared/data/README.md. Prints a Markdown table.
//   slam2d_bench_solvers [--repeats N] [--only SUBSTRING] [--data DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/bench_main.h"
#include "slam2d/backend/initial_guess.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/core/graph_io.h"

namespace {

using namespace slam2d;

struct Dataset {
  const char* file;
  double reference_chi2;
};

const Dataset kDatasets[] = {
    {"g2o/intel.g2o", 546.461112},
    {"carlone/input_INTEL_g2o.g2o", 215.831117},
    {"carlone/INTEL_P_toro.graph", 212.697318},
    {"sesync/intel.g2o", 45.004696},
    {"carlone/input_M3500_g2o.g2o", 137.912951},
    {"carlone/input_M3500b_g2o.g2o", 5325.473419},
    {"carlone/M3500_P_toro.graph", 3534.733542},
    {"g2o/manhattanOlson3500.g2o", 146.076613},
    {"vertigo/manhattanOlson3500_Olson.g2o", 146.076745},
    {"sesync/manhattan.g2o", 3549.036566},
    {"sesync/city10000.g2o", 511.985164},
    {"sesync/ais2klinik.g2o.gz", 172.815579},
    {"sesync/kitti_00.g2o", 98.322012},
    {"sesync/kitti_02.g2o", 78.764326},
    {"sesync/kitti_05.g2o", 157.104365},
    {"vertigo/ring.g2o", 11.163101},
    {"vertigo/ringCity.g2o", 262.817533},
    {"toro/w10000.graph.gz", 171545.447380},
};

struct Cell {
  double ms = 0.0;
  OptimizationSummary s;
};

Cell Time(const GraphReadResult& read, InitialGuess guess, Solver solver, int repeats) {
  Cell c;
  std::vector<double> times;
  for (int k = -1; k < repeats; ++k) {  // k = -1: an untimed warm-up (heap, caches)
    PoseGraph g = read.graph;
    OptimizerOptions opt;
    opt.solver = solver;
    opt.max_iterations = 1000;
    const auto t0 = std::chrono::steady_clock::now();
    InitializeGuess(g, guess, read.has_vertices);
    c.s = Optimize(g, opt);
    const auto t1 = std::chrono::steady_clock::now();
    if (k >= 0) times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(times.begin(), times.end());
  c.ms = times[times.size() / 2];
  return c;
}

std::string Text(const Cell& c, double reference) {
  char buf[160];
  const double rel = (c.s.final_chi2 - reference) / reference;
  std::snprintf(buf, sizeof buf, "%d it, %.1f ms, χ² %.6f (%+.1e)%s", c.s.iterations, c.ms,
                c.s.final_chi2, rel, c.s.converged ? "" : ", not conv.");
  return buf;
}

int Main(int argc, char** argv) {
  int repeats = 5;
  std::string only;
  std::filesystem::path data = SLAM2D_DEFAULT_SHARED_DATA;
  if (const char* env = std::getenv("SLAM2D_SHARED_DATA")) data = env;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--repeats") && more)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && more)
      only = argv[++i];
    else if (!std::strcmp(argv[i], "--data") && more)
      data = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--repeats N] [--only SUBSTRING] [--data DIR]\n", argv[0]);
      return 2;
    }
  }
  std::printf(
      "| graph | reference χ² | GN, file | LM, file | LM / GN time | GN, LAGO | "
      "LM, LAGO |\n|---|---|---|---|---|---|---|\n");
  for (const Dataset& d : kDatasets) {
    if (!only.empty() && std::string(d.file).find(only) == std::string::npos) continue;
    const std::filesystem::path path = data / "posegraphs" / d.file;
    if (!std::filesystem::exists(path)) {
      std::printf("| %s | missing: %s | | | | | |\n", d.file, path.c_str());
      continue;
    }
    const GraphReadResult read = ReadGraph(path.string());
    // An edges-only file has no guess of its own: the spanning tree stands for it.
    const InitialGuess file =
        read.has_vertices ? InitialGuess::kGiven : InitialGuess::kSpanningTree;
    const Cell gn = Time(read, file, Solver::kGaussNewton, repeats);
    const Cell lm = Time(read, file, Solver::kLevenbergMarquardt, repeats);
    const Cell gn_lago = Time(read, InitialGuess::kLago, Solver::kGaussNewton, repeats);
    const Cell lm_lago = Time(read, InitialGuess::kLago, Solver::kLevenbergMarquardt, repeats);
    std::printf("| %s%s | %.6f | %s | %s | %.2f | %s | %s |\n", d.file,
                read.has_vertices ? "" : " (tree)", d.reference_chi2,
                Text(gn, d.reference_chi2).c_str(), Text(lm, d.reference_chi2).c_str(),
                lm.ms / gn.ms, Text(gn_lago, d.reference_chi2).c_str(),
                Text(lm_lago, d.reference_chi2).c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return slam2d::bench::RunBenchMain("slam2d_bench_solvers", Main, argc, argv);
}
