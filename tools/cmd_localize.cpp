// SPDX-License-Identifier: MIT
// `slam2d localize SESSION LOG -o OUTDIR`: localisation in a saved session's fixed map.
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "progress.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/config/pipeline_config_yaml.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/localizer.h"
#include "slam2d/session/session_io.h"

namespace slam2d::tools {
namespace {

struct LocalizeArgs {
  std::string session, log, out;
  std::string initial_pose;  ///< "x,y,theta" (m, m, rad), map frame
  std::string config;        ///< YAML config: its input, preprocess and localization sections
  bool print_config = false;
  double max_range = 0.0;
  double flaser_increment_deg = 0.0;
  BagReadOptions bag;
};

Pose2 ParsePose(const std::string& text) {
  std::istringstream in(text);
  double v[3];
  char comma1 = 0, comma2 = 0;
  if (!(in >> v[0] >> comma1 >> v[1] >> comma2 >> v[2]) || comma1 != ',' || comma2 != ',' ||
      !(in >> std::ws).eof()) {
    throw Error("--initial-pose '" + text + "': expected x,y,theta (m, m, rad)");
  }
  return {v[0], v[1], v[2]};
}

struct Fed {
  std::size_t scans = 0;
  double first = 0.0, last = 0.0;
  double localize_cpu_s = 0.0;  ///< CPU time in the localiser alone (no log reading)
};

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Gives the log's scans to the localiser; the first scan's laser must match the session's.
Fed FeedScans(const LocalizeArgs& a, const PipelineConfig& config, const Session& session,
              Localizer& localizer) {
  LogReadOptions o;
  o.carmen.flaser_max_range = a.max_range;
  o.carmen.flaser_angle_increment = a.flaser_increment_deg * 3.14159265358979323846 / 180.0;
  o.bag = OverriddenBy(config.bag, a.bag);
  LogReader reader(a.log, o);
  ProgressBar bar("slam2d localize", !Output().quiet, reader.carmen() ? 0 : reader.scanMessages());
  Fed fed;
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  while (std::optional<CarmenRecord> record = reader.Next()) {
    const auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr) continue;
    if (fed.scans == 0) {
      const std::string differs = GeometryMismatch(session.laser, GeometryOf(*scan));
      if (!differs.empty()) {
        throw Error(a.log + ": its laser differs from the one " + a.session +
                    " was mapped with: " + differs);
      }
      fed.first = scan->timestamp;
    }
    fed.last = scan->timestamp;
    const double cpu0 = ThreadCpuSeconds();
    localizer.AddScan(*scan);
    fed.localize_cpu_s += ThreadCpuSeconds() - cpu0;
    ++fed.scans;
    bar.Update(fed.scans, "searches " + std::to_string(localizer.global_searches()));
    const auto now = std::chrono::steady_clock::now();
    if (!bar.tty() && !Output().quiet &&
        now - last_print > std::chrono::seconds(5)) {  // long logs, no terminal
      std::cerr << "slam2d localize: " << fed.scans << " scans\n";
      last_print = now;
    }
  }
  bar.Finish();
  if (fed.scans == 0) throw Error(a.log + ": no laser scans in the log");
  return fed;
}

nlohmann::json PoseJson(const Pose2& p) {
  return {{"x", p.x()}, {"y", p.y()}, {"theta", p.theta()}};
}

/// report.json: counts, events, the stretches of scans not localised, time.
nlohmann::json Report(const LocalizeArgs& a, const Localizer& localizer, const Fed& fed,
                      double wall_s, double cpu_s) {
  std::size_t counts[3] = {0, 0, 0};
  nlohmann::json stretches = nlohmann::json::array();
  const std::vector<LocalizedScan>& scans = localizer.scans();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    ++counts[static_cast<int>(scans[i].state)];
    if (scans[i].state != LocalizationState::kNotLocalized) continue;
    if (i == 0 || scans[i - 1].state != LocalizationState::kNotLocalized) {
      stretches.push_back({{"from", scans[i].timestamp}, {"to", scans[i].timestamp}, {"scans", 0}});
    }
    stretches.back()["to"] = scans[i].timestamp;
    stretches.back()["scans"] = stretches.back()["scans"].get<int>() + 1;
  }
  nlohmann::json events = nlohmann::json::array();
  for (const LocalizationEvent& e : localizer.events()) {
    events.push_back(
        {{"event", ToString(e.kind)}, {"stamp", e.timestamp}, {"pose", PoseJson(e.T_map_robot)}});
  }
  const double duration = fed.last - fed.first;
  nlohmann::json j;
  j["session"] = a.session;
  j["input"] = a.log;
  j["scans"] = scans.size();
  j["localised"] = counts[static_cast<int>(LocalizationState::kLocalized)];
  j["poor_matches"] = counts[static_cast<int>(LocalizationState::kPoor)];
  j["not_localised"] = counts[static_cast<int>(LocalizationState::kNotLocalized)];
  j["localised_fraction"] = scans.empty() ? 0.0
                                          : static_cast<double>(j["localised"].get<std::size_t>()) /
                                                static_cast<double>(scans.size());
  j["global_searches"] = localizer.global_searches();
  j["events"] = events;
  j["not_localised_stretches"] = stretches;
  j["log_duration_s"] = duration;
  j["time_s"] = wall_s;
  j["real_time_factor"] = wall_s > 0 ? duration / wall_s : 0.0;
  // On a shared machine the wall time includes waiting for a core; the CPU time does not.
  j["cpu_s"] = cpu_s;
  j["real_time_factor_cpu"] = cpu_s > 0 ? duration / cpu_s : 0.0;
  j["localizer_cpu_s"] = fed.localize_cpu_s;
  j["real_time_factor_localizer"] = fed.localize_cpu_s > 0 ? duration / fed.localize_cpu_s : 0.0;
  return j;
}

void PrintSummary(const LocalizeArgs& a, const Localizer& localizer, const Fed& fed,
                  const nlohmann::json& report, double wall_s, double cpu_s) {
  std::cout << "slam2d localize: " << fed.scans << " scans, " << report["localised"]
            << " localised (" << std::fixed << std::setprecision(1)
            << 100.0 * report["localised_fraction"].get<double>() << " %), "
            << report["poor_matches"] << " poor, " << report["not_localised"] << " not localised, "
            << localizer.events().size() << " events, " << std::setprecision(2) << wall_s << " s ("
            << std::setprecision(0) << report["real_time_factor"].get<double>()
            << "x real time; CPU " << std::setprecision(2) << cpu_s << " s, "
            << std::setprecision(0) << report["real_time_factor_cpu"].get<double>()
            << "x, of which the localiser " << std::setprecision(2) << fed.localize_cpu_s
            << " s)\n  outputs in " << a.out << ": trajectory.tum report.json\n";
}

void Localize(const LocalizeArgs& a) {
  const PipelineConfig config =
      a.config.empty() ? DefaultPipelineConfig() : ReadPipelineConfig(a.config);
  if (a.print_config) {
    PrintPipelineConfig(std::cout, config);
    return;
  }
  if (a.session.empty() || a.log.empty() || a.out.empty()) {
    throw Error("localize needs a SESSION, a LOG and -o OUTDIR (see --help)");
  }
  const auto start = std::chrono::steady_clock::now();
  const Session session = ReadSession(a.session);
  Localizer localizer(session, config.localization, config.preprocess);
  if (!a.initial_pose.empty()) localizer.SetInitialPose(ParsePose(a.initial_pose));
  const Fed fed = FeedScans(a, config, session, localizer);

  Trajectory trajectory;  // the localised scans only, map frame
  for (const LocalizedScan& s : localizer.scans()) {
    if (s.state == LocalizationState::kLocalized)
      trajectory.push_back({s.timestamp, s.T_map_robot});
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_s = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
  const nlohmann::json report = Report(a, localizer, fed, wall_s, cpu_s);
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  WriteTum((out / "trajectory.tum").string(), trajectory);
  WriteFileAtomically((out / "report.json").string(),
                      [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  if (!Output().quiet) PrintSummary(a, localizer, fed, report, wall_s, cpu_s);
  if (trajectory.empty()) {
    std::cerr << "slam2d: error: no scan of " << a.log << " was localised in " << a.session
              << " (does the log overlap the map?)\n";
    throw CLI::RuntimeError(kExitFailure);
  }
}

}  // namespace

void RegisterLocalizeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "localize", "Localise a laser log in a saved session's map (slam2d run's session.slam2d)");
  auto a = std::make_shared<LocalizeArgs>();
  cmd->add_option("SESSION", a->session, "session.slam2d written by slam2d run")
      ->check(CLI::ExistingFile);
  cmd->add_option("LOG", a->log, "CARMEN log, ROS 1 bag, MCAP file or rosbag2 folder")
      ->check(CLI::ExistingPath);
  cmd->add_option("-o,--output", a->out, "Output directory (created if needed)");
  cmd->add_option("--config", a->config,
                  "YAML config, as slam2d run's: its input, preprocess, localization and "
                  "localization_icp sections apply")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--print-config", a->print_config, "Print the config (defaults or --config's) and exit");
  cmd->add_option(
      "--initial-pose", a->initial_pose,
      "x,y,theta (m, m, rad) of the first scan in the map frame (default: global search)");
  cmd->add_option("--max-range", a->max_range, "The log's 'no return' range, m (0: inferred)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--flaser-increment-deg", a->flaser_increment_deg,
                  "FLASER/RLASER bearing step, deg (0: a 180-degree scanner from -90)")
      ->check(CLI::NonNegativeNumber);
  AddBagOptions(*cmd, a->bag);
  cmd->callback([a] { Localize(*a); });
}

}  // namespace slam2d::tools
