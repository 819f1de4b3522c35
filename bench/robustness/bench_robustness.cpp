// SPDX-License-Identifier: MIT
// False loop closures: injects 10 and 100 (on request also 1000) random false closures into
// M3500, intel and ring, and into the keyframe graph slam2d builds of the shipped simulated
// office log (SLAM2D_HAVE_PIPELINE), optimises without a kernel and with Huber, Cauchy and DCS
// on the loop-closure edges, and prints the aligned ATE to the ground truth (intel: to the
// clean graph's optimum; office: the simulator's true poses at the keyframes' stamps).
//
//   slam2d_bench_robustness [shared-data-dir] [counts, default 10,100] [seed, default 42]
//                           [solver gn|lm, default gn]
//                           [kernels, default none,huber,cauchy,dcs:1,dcs:10]
//                           [datasets, default M3500,intel,ring,office]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "false_closures.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/line_reader.h"
#ifdef SLAM2D_HAVE_PIPELINE
#include "slam2d/core/carmen.h"
#include "slam2d/core/pose_lookup.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/slam_pipeline.h"
#endif

#include "../common/bench_main.h"

namespace slam2d::bench {
namespace {

/// Vertigo's manhattanOlson3500_nodes_groundTruth.dat: "x y theta" per node, in id order.
std::vector<Pose2> ReadNodesDat(const std::string& path) {
  LineReader lines(path);
  std::vector<Pose2> poses;
  std::string line;
  while (lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.empty()) continue;
    if (f.size() != 3) throw ParseError(path, lines.lineNumber(), "expected x y theta");
    poses.emplace_back(ParseDouble(f[0], "x", lines), ParseDouble(f[1], "y", lines),
                       ParseDouble(f[2], "theta", lines));
  }
  return poses;
}

struct Dataset {
  std::string name;
  PoseGraph graph;
  std::vector<Pose2> reference;
  std::string reference_kind;
};

#ifdef SLAM2D_HAVE_PIPELINE
/// slam2d's own keyframe graph of a shipped simulated log (data/NAME), as `slam2d run` builds
/// it, with the simulator's true poses at the keyframes' stamps as the reference.
Dataset SimulatedRun(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SLAM2D_SOURCE_DIR) / "data" / name;
  SlamPipeline pipeline;
  CarmenReader reader((dir / "log.clf.gz").string());
  while (auto record = reader.Next()) {
    if (const auto* scan = std::get_if<LaserScan>(&*record)) pipeline.AddScan(*scan);
  }
  pipeline.Finish();
  const PoseLookup truth(ReadTum((dir / "groundtruth.tum").string()));
  Dataset d{name, pipeline.graph(), {}, "simulator's truth"};
  for (const Node& n : d.graph.nodes()) {
    const auto p = truth.At(n.timestamp);
    if (!p) throw Error(name + ": keyframe stamp outside the ground truth");
    d.reference.push_back(*p);
  }
  return d;
}
#endif

Solver g_solver = Solver::kGaussNewton;

OptimizerOptions Options(const std::string& kernel) {
  OptimizerOptions o;
  o.solver = g_solver;
  o.max_iterations = 100;
  o.SetKernel(EdgeKind::kLoopClosure, ParseRobustKernel(kernel));
  return o;
}

struct Outcome {
  double ate = 0.0;
  double ms = 0.0;
  int iterations = 0;
  StopReason stop = StopReason::kMaxIterations;
};

Outcome Solve(PoseGraph graph, const std::string& kernel, const std::vector<Pose2>& reference) {
  const auto t0 = std::chrono::steady_clock::now();
  const OptimizationSummary s = Optimize(graph, Options(kernel));
  Outcome out;
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.iterations = s.iterations;
  out.stop = s.stop_reason;
  out.ate = AlignedAte(Poses(graph), reference);
  return out;
}

std::vector<std::size_t> ParseCounts(const std::string& text) {
  std::vector<std::size_t> counts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) counts.push_back(std::stoul(item));
  return counts;
}

/// The datasets named in the comma-separated `names` (M3500, intel, ring and, with the pipeline,
/// the shipped simulated runs), with their references.
std::vector<Dataset> LoadDatasets(const std::filesystem::path& root, const std::string& names) {
  const std::string wanted = "," + names + ",";
  const auto want = [&](const std::string& name) {
    return wanted.find("," + name + ",") != std::string::npos;
  };
  std::vector<Dataset> datasets;
  if (want("M3500")) {
    Dataset d{"M3500", ReadGraph((root / "posegraphs/vertigo/manhattanOlson3500_Olson.g2o").string()).graph,
              ReadNodesDat((root / "posegraphs/vertigo/manhattanOlson3500_nodes_groundTruth.dat").string()),
              "ground truth"};
    datasets.push_back(std::move(d));
  }
  if (want("intel")) {
    Dataset d{"intel", ReadGraph((root / "posegraphs/g2o/intel.g2o").string()).graph, {}, "clean optimum"};
    PoseGraph clean = d.graph;
    Optimize(clean, Options("none"));
    d.reference = Poses(clean);
    datasets.push_back(std::move(d));
  }
  if (want("ring")) {
    Dataset d{"ring", ReadGraph((root / "posegraphs/vertigo/ring.g2o").string()).graph,
              Poses(ReadGraph((root / "posegraphs/vertigo/ring_groundTruth.g2o").string()).graph),
              "ground truth"};
    datasets.push_back(std::move(d));
  }
#ifdef SLAM2D_HAVE_PIPELINE
  for (const char* name : {"office", "corridor", "building"}) {
    if (want(name)) datasets.push_back(SimulatedRun(name));
  }
#endif
  return datasets;
}

/// One table row per count of false closures (0 and `counts`) of dataset `d`, each kernel's ATE
/// against the clean graph's; the worst ratio at 100 closures goes into `worst_ratio_100`.
void PrintDatasetRows(const Dataset& d, const std::vector<std::size_t>& counts,
                      const std::vector<std::string>& kernels, const FalseClosureOptions& fc,
                      std::map<std::string, double>& worst_ratio_100) {
  if (d.reference.size() != d.graph.numNodes()) {
    throw Error(d.name + ": reference has " + std::to_string(d.reference.size()) + " poses, graph " +
                std::to_string(d.graph.numNodes()));
  }
  const Outcome clean = Solve(d.graph, "none", d.reference);
  std::vector<std::size_t> all = {0};
  all.insert(all.end(), counts.begin(), counts.end());
  for (std::size_t count : all) {
    PoseGraph g = d.graph;
    AddFalseClosures(g, count, fc);
    std::printf("| %s (%s) | %zu |", d.name.c_str(), d.reference_kind.c_str(), count);
    std::string times;
    for (const auto& k : kernels) {
      const Outcome o = Solve(g, k, d.reference);
      // A zero clean error (intel against its own optimum) has no ratio: report absolute.
      if (clean.ate > 1e-9) {
        std::printf(" %.4f (%.2fx) |", o.ate, o.ate / clean.ate);
      } else {
        std::printf(" %.4f |", o.ate);
      }
      if (count == 100 && clean.ate > 1e-9) {
        worst_ratio_100[k] = std::max(worst_ratio_100[k], o.ate / clean.ate);
      }
      char cell[64];
      std::snprintf(cell, sizeof cell, "%s%ld (%d%s)", times.empty() ? "" : "/", static_cast<long>(o.ms),
                    o.iterations, o.stop == StopReason::kMaxIterations ? "!" : "");
      times += cell;
    }
    std::printf(" %s |\n", times.c_str());
    std::fflush(stdout);
  }
}

int Main(int argc, char** argv) {
  const std::filesystem::path root = argc > 1 && *argv[1] ? argv[1] : SLAM2D_DEFAULT_SHARED_DATA;
  const std::vector<std::size_t> counts = ParseCounts(argc > 2 && *argv[2] ? argv[2] : "10,100");
  FalseClosureOptions fc;
  fc.seed = argc > 3 ? std::stoull(argv[3]) : 42;
  const std::string solver = argc > 4 ? argv[4] : "gn";
  if (solver != "gn" && solver != "lm") throw Error("solver must be gn or lm, got '" + solver + "'");
  g_solver = solver == "gn" ? Solver::kGaussNewton : Solver::kLevenbergMarquardt;
  std::vector<std::string> kernels = {"none", "huber", "cauchy", "dcs:1", "dcs:10"};
  if (argc > 5 && *argv[5]) {
    kernels.clear();
    std::stringstream ss(argv[5]);
    for (std::string k; std::getline(ss, k, ',');) kernels.push_back(k);
  }

  const std::vector<Dataset> datasets = LoadDatasets(root, argc > 6 ? argv[6] : "M3500,intel,ring,office");
  std::printf("false loop closures: x, y ~ U(+-%.0f m), theta ~ U(+-pi), information of a random true "
              "closure, seed %llu; %s <= 100 iterations; kernels on kLoopClosure edges only\n",
              fc.max_translation, static_cast<unsigned long long>(fc.seed), solver == "gn" ? "Gauss-Newton" : "LM");
  std::printf("ATE = RMSE of positions after rigid 2-D alignment, m\n\n");
  std::printf("| dataset (reference) | false closures |");
  for (const auto& k : kernels) std::printf(" %s ATE m (vs clean) |", k.c_str());
  std::printf(" time ms (iterations, ! = cap) per kernel |\n|---|---:|");
  for (std::size_t i = 0; i < kernels.size(); ++i) std::printf("---:|");
  std::printf("---|\n");

  const auto t_start = std::chrono::steady_clock::now();
  // Per kernel: the largest ATE / clean ATE over the graphs with a ground truth, at 100 closures.
  std::map<std::string, double> worst_ratio_100;
  for (const Dataset& d : datasets) PrintDatasetRows(d, counts, kernels, fc, worst_ratio_100);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("\nrobustness total_s=%.1f", total_s);
  for (const auto& [k, r] : worst_ratio_100) std::printf(" worst_ratio_at_100[%s]=%.3f", k.c_str(), r);
  std::printf("\n");
  return 0;
}

}  // namespace
}  // namespace slam2d::bench

int main(int argc, char** argv) {
  return slam2d::bench::RunBenchMain("slam2d_bench_robustness", slam2d::bench::Main, argc, argv);
}
