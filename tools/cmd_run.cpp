// SPDX-License-Identifier: MIT
// `slam2d run LOG -o OUTDIR`: the whole pipeline, from a laser log to trajectory, graph, map.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "pipeline_config_yaml.h"
#include "progress.h"
#include "run_outputs.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/line_reader.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "verbose_observer.h"

namespace slam2d::tools {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted = true; }

struct RunArgs {
  std::string log;
  std::string out;
  std::string config;
  bool print_config = false;
  bool strict = false;
  bool verbose = false;
  bool no_map = false;
  bool map_keyframes_only = false;
  double resolution = 0.05;
  double max_range = 0.0;
  double flaser_increment_deg = 0.0;
};

std::size_t CountScans(const std::string& path) {
  LineReader lines(path);
  std::string line;
  std::size_t n = 0;
  while (lines.Next(line)) {
    n += line.starts_with("FLASER") || line.starts_with("RLASER") || line.starts_with("ROBOTLASER") ||
         line.starts_with("RAWLASER");
  }
  return n;
}

double PeakMemoryMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

/// The graph's nodes (keyframes) in node-id order, stamped: graph.g2o has no stamps, and
/// `slam2d eval` needs them to score the loop closures against ground truth.
Trajectory KeyframeTrajectory(const PoseGraph& graph) {
  std::vector<Node> nodes = graph.nodes();
  std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.id < b.id; });
  Trajectory keyframes;
  for (const Node& n : nodes) keyframes.push_back({n.timestamp, n.pose});
  return keyframes;
}

void Run(const RunArgs& a) {
  const PipelineConfig config = a.config.empty() ? DefaultPipelineConfig() : ReadPipelineConfig(a.config);
  if (a.print_config) {
    PrintPipelineConfig(std::cout, config);
    return;
  }
  if (a.log.empty() || a.out.empty()) throw Error("run needs a LOG and -o OUTDIR (see --help)");
  std::filesystem::create_directories(a.out);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto start = std::chrono::steady_clock::now();

  CarmenReadOptions read_options;
  read_options.flaser_max_range = a.max_range;
  read_options.flaser_angle_increment = a.flaser_increment_deg * 3.14159265358979323846 / 180.0;
  CarmenReader reader(a.log, read_options);
  ProgressBar bar("slam2d run", ::isatty(STDERR_FILENO) == 1 ? CountScans(a.log) : 0);
  SlamPipeline pipeline(config);
  VerboseObserver verbose(stderr);
  if (a.verbose) pipeline.SetObserver(&verbose);
  std::vector<LaserScan> scans;  // kept for the map
  std::size_t bad_lines = 0;
  std::vector<std::string> bad_examples;
  double read_s = 0.0;
  for (;;) {
    if (g_interrupted) break;
    std::optional<CarmenRecord> record;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      record = reader.Next();
    } catch (const ParseError& e) {
      if (a.strict) throw;
      ++bad_lines;
      if (bad_examples.size() < 5) {
        bad_examples.push_back(e.what());
        std::cerr << "slam2d: warning: skipping " << e.what() << "\n";
      }
      continue;
    }
    read_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!record) break;
    auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr) continue;
    pipeline.AddScan(*scan);
    if (!a.no_map) scans.push_back(std::move(*scan));
    bar.Update(pipeline.stats().scans, "loops " + std::to_string(pipeline.stats().loop_closures));
  }
  bar.Finish();
  const bool partial = g_interrupted.load();
  if (pipeline.stats().scans == 0) {
    throw Error(a.log + ": no laser records (FLASER, RLASER, ROBOTLASER1, RAWLASER1-4) in the log");
  }
  pipeline.Finish();

  const Trajectory trajectory = pipeline.trajectory();
  const std::filesystem::path out(a.out);
  WriteTum((out / "trajectory.tum").string(), trajectory);
  WriteG2o((out / "graph.g2o").string(), pipeline.graph());
  WriteTum((out / "keyframes.tum").string(), KeyframeTrajectory(pipeline.graph()));
  double map_s = 0.0;
  if (!a.no_map) {
    const auto t0 = std::chrono::steady_clock::now();
    MapOutputOptions mo;
    mo.resolution = a.resolution;
    mo.keyframes_only = a.map_keyframes_only;
    mo.max_range = config.preprocess.max_range;
    WriteRunMaps(out.string(), pipeline, scans, trajectory, mo);
    map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const PipelineStats& s = pipeline.stats();
  nlohmann::json j;
  j["input"] = a.log;
  j["config"] = a.config.empty() ? "defaults" : a.config;
  j["partial"] = partial;
  if (partial) j["partial_reason"] = "interrupted by a signal: the result covers the scans read so far";
  j["scans"] = s.scans;
  j["keyframes"] = s.keyframes;
  j["loop_closures"] = {{"candidates_verified", s.loop_candidates},
                        {"accepted", s.loop_closures},
                        {"added_by_refinement", s.refined_closures},
                        {"refinement_degenerate_kept_partial", s.refined_degenerate_partial},
                        {"gated_with_the_chain_covariance", s.loop_chain_gated},
                        {"rejected_by_icp", s.loop_rejected_icp},
                        {"rejected_degenerate", s.loop_rejected_degenerate},
                        {"degenerate_kept_partial", s.loop_degenerate_partial},
                        {"ambiguous_kept_partial", s.loop_ambiguous_partial},
                        {"rejected_ambiguous_beyond_half_period", s.loop_rejected_alias},
                        {"rejected_outside_search_window", s.loop_rejected_outside_window},
                        {"rejected_by_chi2_gate", s.loop_rejected_gate}};
  j["tracking"] = {{"icp_failures_placed_by_odometry", s.tracking_icp_failures},
                   {"poor_matches_searched_again", s.tracking_researched},
                   {"recovered_by_the_search", s.tracking_recovered},
                   {"poor_matches_placed_by_odometry", s.tracking_poor_placed_by_odometry},
                   {"good_matches_polished_again", s.tracking_polished_again},
                   {"moved_points_left_out", s.moved_points},
                   {"degenerate_matches", s.degenerate_matches},
                   {"scans_with_too_few_points", s.empty_scans},
                   {"scans_with_few_returns", s.sparse_scans}};
  j["reoptimizations"] = {{"count", s.optimizations},
                          {"median_ms", Median(s.optimization_ms)},
                          {"p95_ms", Percentile(s.optimization_ms, 0.95)},
                          {"max_ms", s.optimization_ms.empty() ? 0.0 : *std::max_element(s.optimization_ms.begin(), s.optimization_ms.end())}};
  j["time_s"] = {{"read", read_s},           {"preprocess", s.preprocess_s},
                 {"tracking", s.tracking_s}, {"loop_search", s.loop_search_s},
                 {"reoptimize", s.optimize_s}, {"final_optimize", s.final_optimize_s},
                 {"map", map_s},             {"total_wall", wall}};
  const double duration = s.last_timestamp - s.first_timestamp;
  j["log_duration_s"] = duration;
  j["real_time_factor"] = wall > 0 ? duration / wall : 0.0;
  j["peak_memory_mb"] = PeakMemoryMb();
  j["input_issues"] = {{"bad_lines_skipped", bad_lines},
                       {"examples", bad_examples},
                       {"timestamps_backwards", s.timestamps_backwards},
                       {"beam_count_changes", s.beam_count_changes},
                       {"time_gaps", s.time_gaps},
                       {"longest_time_gap_s", s.longest_time_gap}};
  std::vector<std::string> warnings = s.warnings;
  if (bad_lines > 0) warnings.push_back(std::to_string(bad_lines) + " bad lines skipped");
  j["warnings"] = warnings;
  WriteFileAtomically((out / "report.json").string(), [&](std::ostream& os) { os << j.dump(2) << "\n"; });

  std::cout << "slam2d run: " << s.scans << " scans, " << s.keyframes << " keyframes, "
            << s.loop_closures << "/" << s.loop_candidates << " loop closures accepted, "
            << std::fixed << std::setprecision(2) << wall << " s (" << std::setprecision(0)
            << (wall > 0 ? duration / wall : 0.0) << "x real time), peak " << PeakMemoryMb()
            << " MB" << (partial ? ", PARTIAL (interrupted)" : "") << "\n"
            << "  outputs in " << a.out << ": trajectory.tum graph.g2o keyframes.tum"
            << (a.no_map ? "" : " map.pgm map.yaml map.png") << " report.json\n";
  for (const auto& w : warnings) std::cout << "  warning: " << w << "\n";
  if (partial) throw CLI::RuntimeError(130);
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run SLAM on a CARMEN laser log: trajectory, pose graph, map, report");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("LOG", a->log, "CARMEN log (.clf/.log, optionally .gz)")->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->out, "Output directory (created if needed)");
  cmd->add_option("--config", a->config, "YAML config (see --print-config)")->check(CLI::ExistingFile);
  cmd->add_flag("--print-config", a->print_config, "Print the configuration (defaults, or --config merged) and exit");
  cmd->add_flag("--verbose", a->verbose,
                "Print every tracking match and loop-closure decision on stderr, one line each");
  cmd->add_flag("--strict", a->strict, "Stop at the first bad line instead of skipping it");
  cmd->add_flag("--no-map", a->no_map, "Skip the occupancy-grid outputs");
  cmd->add_flag("--map-keyframes-only", a->map_keyframes_only, "Build the map from keyframe scans only");
  cmd->add_option("--resolution", a->resolution, "Map resolution, m per cell")->check(CLI::PositiveNumber);
  cmd->add_option("--max-range", a->max_range, "The log's 'no return' range, m (default: inferred)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--flaser-increment-deg", a->flaser_increment_deg,
                  "FLASER/RLASER bearing step, deg (default: 180-degree scanner from -90)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([a] { Run(*a); });
}

}  // namespace slam2d::tools
