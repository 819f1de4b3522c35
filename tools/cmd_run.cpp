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
#include <set>
#include <sstream>

#include "commands.h"
#include "map_check.h"
#include "progress.h"
#include "run_outputs.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/config/pipeline_config_yaml.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/line_reader.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/localizer.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/session/session_io.h"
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
  bool markdown = false;
  bool strict = false;
  bool no_map = false;
  bool map_keyframes_only = false;
  double resolution = 0.05;
  double max_range = 0.0;
  double flaser_increment_deg = 0.0;
  std::string sensor;  ///< laser record type to use (empty: every laser record)
  BagReadOptions bag;
  std::string resume;  ///< session.slam2d to continue
};

/// --resume: the log's first scans are held and localised in the session's map; the pipeline
/// starts at the first scan placed there, and is given the held scans from it on.
class ResumeStart {
 public:
  ResumeStart(const RunArgs& a, const PipelineConfig& config, Session session)
      : args_(a),
        session_(std::move(session)),
        localizer_(std::in_place, *session_, config.localization, config.preprocess) {
    info_.session = a.resume;
    info_.keyframes = session_->keyframes.size();
  }

  bool started() const { return started_; }
  /// Holds `scan` and gives it to the localiser; once a scan is placed, starts the pipeline.
  void Hold(const LaserScan& scan, SlamPipeline& pipeline, CompactScans* scans) {
    if (localizer_->scans().empty()) {
      const std::string differs = GeometryMismatch(session_->laser, GeometryOf(scan));
      if (!differs.empty()) {
        throw Error(args_.log + ": its laser differs from the one " + args_.resume +
                    " was mapped with: " + differs);
      }
    }
    localizer_->AddScan(scan);
    held_.push_back(scan);
    if (localizer_->events().empty()) return;  // not placed yet
    const std::vector<LocalizedScan>& placed = localizer_->scans();
    std::size_t first = 0;
    while (first < placed.size() && placed[first].state != LocalizationState::kLocalized) ++first;
    if (first == placed.size()) return;
    started_ = true;
    info_.start_scan = first;
    info_.T_map_start = placed[first].T_map_robot;
    localizer_.reset();  // its map's tree and grids are not needed any more
    pipeline.Resume(std::move(*session_), info_.T_map_start);  // the pipeline keeps it
    session_.reset();
    for (std::size_t i = first; i < held_.size(); ++i) {
      pipeline.AddScan(held_[i]);
      if (scans != nullptr) scans->Add(held_[i]);
    }
    held_ = {};
  }
  /// What report.json says of the resumed start.
  RunReport::Resume Info(const SlamPipeline& pipeline) const {
    RunReport::Resume r = info_;
    for (const LoopClosure& c : pipeline.loop_closures()) {
      r.closures_to_session += static_cast<std::size_t>(c.from.value) < r.keyframes;
    }
    return r;
  }

 private:
  const RunArgs& args_;
  std::optional<Session> session_;  ///< until the pipeline takes it
  std::optional<Localizer> localizer_;
  std::vector<LaserScan> held_;
  bool started_ = false;
  RunReport::Resume info_;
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

/// The graph's nodes (keyframes) in node-id order, stamped: graph.g2o has no stamps, and
/// `slam2d eval` needs them to score the loop closures against ground truth.
Trajectory KeyframeTrajectory(const PoseGraph& graph) {
  std::vector<Node> nodes = graph.nodes();
  std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.id < b.id; });
  Trajectory keyframes;
  for (const Node& n : nodes) keyframes.push_back({n.timestamp, n.pose});
  return keyframes;
}

/// Gives the log's scans to the pipeline, to the log's end or a signal, and keeps what the map
/// needs of them (unless --no-map); bad lines are skipped (unless --strict) and counted in
/// `report`.
void FeedScans(const RunArgs& a, const PipelineConfig& config, SlamPipeline& pipeline,
               CompactScans& scans, RunReport& report, ResumeStart* resume) {
  LogReadOptions read_options;
  read_options.carmen.flaser_max_range = a.max_range;
  read_options.carmen.flaser_angle_increment =
      a.flaser_increment_deg * 3.14159265358979323846 / 180.0;
  read_options.bag = OverriddenBy(config.bag, a.bag);
  const auto open_start = std::chrono::steady_clock::now();
  LogReader reader(a.log, read_options);
  report.read_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - open_start).count();
  report.input_format = reader.formatName();
  report.input_compression = reader.compression();
  if (reader.format() != LogFormat::kCarmen) {
    report.input_is_bag = true;
    report.input_topics = reader.chosen();
  }
  if (reader.format() != LogFormat::kCarmen && !Output().quiet) {
    std::cerr << "slam2d run: " << report.input_format
              << (report.input_compression.empty() || report.input_compression == "none"
                      ? ""
                      : " (" + report.input_compression + ")")
              << ", " << reader.description() << "\n";
  }
  const bool tty = ::isatty(STDERR_FILENO) == 1 && !Output().quiet;
  ProgressBar bar("slam2d run", tty,
                  !tty              ? 0
                  : reader.carmen() ? CountScans(a.log)
                                    : reader.scanMessages());
  LogDuration clock{.max_step = config.input.max_time_gap};
  std::set<std::string> other_sensors;  // of the laser records --sensor left out
  for (;;) {
    if (g_interrupted) break;
    std::optional<CarmenRecord> record;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      record = reader.Next();
    } catch (const ParseError& e) {
      if (a.strict) throw;
      ++report.bad_lines;
      if (report.bad_examples.size() < 5) {
        report.bad_examples.push_back(e.what());
        std::cerr << "slam2d: warning: skipping " << e.what() << "\n";
      }
      continue;
    }
    report.read_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!record) break;
    auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr) continue;
    if (!a.sensor.empty() && scan->sensor != a.sensor) {
      other_sensors.insert(scan->sensor);
      continue;
    }
    clock.Add(scan->timestamp);
    if (!report.laser) report.laser = GeometryOf(*scan);
    if (resume != nullptr && !resume->started()) {
      resume->Hold(*scan, pipeline, a.no_map ? nullptr : &scans);
      continue;
    }
    pipeline.AddScan(*scan);
    if (!a.no_map) scans.Add(*scan);
    bar.Update(pipeline.stats().scans, "loops " + std::to_string(pipeline.stats().loop_closures));
  }
  bar.Finish();
  report.log_duration_s = clock.seconds;
  if (pipeline.stats().scans == 0 && !a.sensor.empty()) {
    std::string seen;
    for (const std::string& name : other_sensors) seen += (seen.empty() ? "" : ", ") + name;
    throw Error(
        a.log + ": no laser record of --sensor " + a.sensor +
        (seen.empty() ? std::string(" (the log has none)") : " (the log has: " + seen + ")"));
  }
  // A bag's scans that could not be placed count as the log's bad records.
  report.bad_lines += reader.skippedScans();
  for (const std::string& w : reader.warnings()) {
    if (report.bad_examples.size() < 5) report.bad_examples.push_back(w);
    std::cerr << "slam2d: warning: skipping " << w << "\n";
  }
}

/// trajectory.tum, graph.g2o, keyframes.tum and (unless --no-map) the maps; returns the
/// seconds the maps took.
double WriteEstimates(const RunArgs& a, const PipelineConfig& config,
                      const SlamPipeline& pipeline, const CompactScans& scans) {
  const Trajectory trajectory = pipeline.trajectory();
  const std::filesystem::path out(a.out);
  WriteTum((out / "trajectory.tum").string(), trajectory);
  WriteG2o((out / "graph.g2o").string(), pipeline.graph());
  WriteTum((out / "keyframes.tum").string(), KeyframeTrajectory(pipeline.graph()));
  if (a.no_map) return 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  MapOutputOptions mo;
  mo.resolution = a.resolution;
  mo.keyframes_only = a.map_keyframes_only;
  mo.max_range = config.preprocess.max_range;
  mo.map_consistency_png = config.map_consistency.enabled;
  WriteRunMaps(out.string(), pipeline, scans, trajectory, mo);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// session.slam2d: the keyframes, the graph, the configuration and the laser, for localize.
void WriteSessionFile(const RunArgs& a, const PipelineConfig& config, const SlamPipeline& pipeline,
                      const RunReport& report) {
  Session session = pipeline.MakeSession();
  session.laser = report.laser.value_or(LaserGeometry{});
  std::ostringstream yaml;
  PrintPipelineConfig(yaml, config);
  session.config_yaml = yaml.str();
  WriteSession((std::filesystem::path(a.out) / "session.slam2d").string(), session);
}

void PrintSummary(const RunArgs& a, const PipelineStats& s, const RunReport& r) {
  if (Output().quiet) {
    for (const auto& w : RunWarnings(s, r)) std::cerr << "slam2d run: warning: " << w << "\n";
    return;
  }
  const std::optional<double> rtf = RealTimeFactor(r.log_duration_s, r.wall_s);
  std::ostringstream speed;
  speed << std::fixed << std::setprecision(0);
  if (rtf) {
    speed << *rtf << "x real time";
  } else {
    speed << "real-time factor n/a: the stamps give no duration";
  }
  std::cout << "slam2d run: " << s.scans << " scans, " << s.keyframes << " keyframes, "
            << s.loop_closures << "/" << s.loop_candidates << " loop closures accepted, "
            << std::fixed << std::setprecision(2) << r.wall_s << " s (" << speed.str() << "), peak "
            << std::setprecision(0) << r.peak_memory_mb << " MB"
            << (r.partial ? ", PARTIAL (interrupted)" : "") << "\n"
            << "  outputs in " << a.out << ": trajectory.tum graph.g2o keyframes.tum session.slam2d"
            << (a.no_map ? "" : " map.pgm map.yaml map.png") << " report.json\n";
  if (r.resume) {
    std::cout << "  resumed " << r.resume->session << " (" << r.resume->keyframes
              << " keyframes): localised from scan " << r.resume->start_scan << ", "
              << r.resume->closures_to_session << " loop closures to its keyframes\n";
  }
  for (const auto& w : RunWarnings(s, r)) std::cout << "  warning: " << w << "\n";
}

void Run(const RunArgs& a) {
  if (a.print_config && a.markdown) {
    if (!a.config.empty()) throw Error("--markdown documents the defaults: leave out --config");
    PrintParameterReference(std::cout);
    return;
  }
  const PipelineConfig config = a.config.empty() ? DefaultPipelineConfig() : ReadPipelineConfig(a.config);
  if (a.print_config) {
    PrintPipelineConfig(std::cout, config);
    return;
  }
  if (a.log.empty() || a.out.empty()) throw Error("run needs a LOG and -o OUTDIR (see --help)");
  std::optional<ResumeStart> resume;  // with --resume: holds the session until it is placed
  if (!a.resume.empty()) resume.emplace(a, config, ReadSession(a.resume));

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const auto start = std::chrono::steady_clock::now();

  SlamPipeline pipeline(config);
  VerboseObserver verbose(stderr);
  if (Output().verbose) pipeline.SetObserver(&verbose);
  CompactScans scans;  // what the map needs of every scan
  RunReport report;
  report.input = a.log;
  report.config = a.config.empty() ? "defaults" : a.config;
  FeedScans(a, config, pipeline, scans, report, resume ? &*resume : nullptr);
  report.partial = g_interrupted.load();
  if (resume && !resume->started()) {
    throw Error("no scan of " + a.log + " was localised in " + a.resume +
                "'s map (does the log overlap it?); nothing written");
  }
  if (pipeline.stats().scans == 0) {
    throw Error(a.log +
                (DetectLogFormat(a.log) == LogFormat::kCarmen
                     ? ": no laser records (FLASER, RLASER, ROBOTLASER1, RAWLASER1-4) in the log"
                     : ": no scan of the bag could be placed (see the warnings)"));
  }
  pipeline.Finish();
  if (resume) report.resume = resume->Info(pipeline);  // with the refinement's closures

  std::filesystem::create_directories(a.out);
  report.map_s = WriteEstimates(a, config, pipeline, scans);
  WriteSessionFile(a, config, pipeline, report);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.peak_memory_mb = PeakMemoryMb();
  if (config.map_consistency.enabled) {
    report.map_consistency = &pipeline.map_consistency();
    for (const Node& n : pipeline.graph().nodes()) report.keyframe_stamps.push_back(n.timestamp);
    for (const std::string& w : MapConsistencyWarnings(pipeline.map_consistency())) {
      std::cerr << "slam2d: warning: " << w << "\n";
    }
  }
  WriteRunReport((std::filesystem::path(a.out) / "report.json").string(), pipeline.stats(), report);
  PrintSummary(a, pipeline.stats(), report);
  if (report.partial) throw CLI::RuntimeError(130);
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Run SLAM on a laser log (CARMEN or ROS bag): trajectory, pose graph, map, report");
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("LOG", a->log,
                  "CARMEN log (.clf/.log, optionally .gz), ROS 1 bag, MCAP file or rosbag2 folder")
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", a->out, "Output directory (created if needed)");
  cmd->add_option("--config", a->config, "YAML config (see --print-config)")->check(CLI::ExistingFile);
  auto* print_config = cmd->add_flag("--print-config", a->print_config,
                                     "Print the configuration (defaults, or --config merged) and exit");
  cmd->add_flag("--markdown", a->markdown,
                "With --print-config: print the parameter reference (docs/parameters.md) instead")
      ->needs(print_config);
  cmd->add_flag("--strict", a->strict, "Stop at the first bad line instead of skipping it");
  cmd->add_flag("--no-map", a->no_map, "Skip the occupancy-grid outputs");
  cmd->add_flag("--map-keyframes-only", a->map_keyframes_only, "Build the map from keyframe scans only");
  cmd->add_option("--resolution", a->resolution, "Map resolution, m per cell")->check(CLI::PositiveNumber);
  cmd->add_option("--max-range", a->max_range, "The log's 'no return' range, m (0: inferred)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--flaser-increment-deg", a->flaser_increment_deg,
                  "FLASER/RLASER bearing step, deg (0: a 180-degree scanner from -90)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sensor", a->sensor,
                  "Laser record type to use, e.g. FLASER or RLASER (default: every laser record)");
  AddBagOptions(*cmd, a->bag);
  cmd->add_option("--resume", a->resume,
                  "session.slam2d to continue: the log is localised in its map, then mapping "
                  "goes on in its frame, closing loops to its keyframes (one graph, one map)")
      ->check(CLI::ExistingFile);
  cmd->callback([a] { Run(*a); });
}

}  // namespace slam2d::tools
