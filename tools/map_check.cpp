// SPDX-License-Identifier: MIT
#include "map_check.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <variant>

#include "slam2d/config/pipeline_config_yaml.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/trajectory.h"

namespace slam2d::tools {
namespace {

nlohmann::json Point(const Eigen::Vector2d& p) { return {{"x", p.x()}, {"y", p.y()}}; }

nlohmann::json Keyframes(const std::vector<std::size_t>& ids, const std::vector<double>& stamps) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k : ids) {
    out.push_back({{"node", k}, {"stamp", k < stamps.size() ? stamps[k] : 0.0}});
  }
  return out;
}

}  // namespace

nlohmann::json MapConsistencyJson(const MapConsistency& check, const std::vector<double>& stamps) {
  nlohmann::json regions = nlohmann::json::array();
  for (const InconsistentRegion& r : check.regions) {
    regions.push_back({{"centre", Point(r.centre)},
                       {"min", Point(r.min)},
                       {"max", Point(r.max)},
                       {"length_m", r.length},
                       {"width_m", r.width},
                       {"beams", r.beams},
                       {"traversals", r.traversals},
                       {"keyframes", Keyframes(r.keyframes, stamps)},
                       {"seen_through_by", Keyframes(r.viewers, stamps)}});
  }
  return {{"score", check.score},
          {"consistent", check.regions.empty()},
          {"endpoints_tested", check.tested},
          {"endpoints_contradicted", check.contradicted},
          {"regions", regions}};
}

std::vector<std::string> MapConsistencyWarnings(const MapConsistency& check) {
  std::vector<std::string> out;
  for (const InconsistentRegion& r : check.regions) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the map contradicts itself near (%.1f, %.1f): a loop closure was probably "
                  "missed (a %.1f m structure hit by %zu keyframes, seen through by %zu others)",
                  r.centre.x(), r.centre.y(), r.length, r.keyframes.size(), r.viewers.size());
    out.emplace_back(buf);
  }
  return out;
}

void WriteMapConsistencyPng(const std::string& path, const MapRows& map,
                            const MapConsistency& check) {
  MapPngOptions options;
  options.scale = map.width * map.height < 1000 * 1000 ? 2 : 1;
  const int s = options.scale;
  const Rgb kLoose{255, 150, 0}, kRegion{230, 0, 0};
  std::vector<PixelLine> lines;
  for (const ContradictedPoint& c : check.points) {
    const Eigen::Vector2d p = MapPixel(map, s, c.p);
    lines.push_back({p.x(), p.y(), p.x(), p.y(), c.region < 0 ? kLoose : kRegion, s + 1});
  }
  for (const InconsistentRegion& r : check.regions) {
    const Eigen::Vector2d a = MapPixel(map, s, r.min - Eigen::Vector2d(0.2, 0.2));
    const Eigen::Vector2d b = MapPixel(map, s, r.max + Eigen::Vector2d(0.2, 0.2));
    lines.push_back({a.x(), a.y(), b.x(), a.y(), kRegion, 2});
    lines.push_back({b.x(), a.y(), b.x(), b.y(), kRegion, 2});
    lines.push_back({b.x(), b.y(), a.x(), b.y(), kRegion, 2});
    lines.push_back({a.x(), b.y(), a.x(), a.y(), kRegion, 2});
  }
  WriteMapPictureRows(path, map, lines, options);
}

namespace {

/// report.json of a run directory, or an empty object when it has none.
nlohmann::json ReadReport(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "report.json";
  if (!std::filesystem::exists(path)) return nlohmann::json::object();
  std::ifstream in(path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path.string() + ": not JSON (" + e.what() + ")");
  }
}

std::string FromReport(const nlohmann::json& report, const char* key, const std::string& dir) {
  if (!report.contains(key) || !report[key].is_string()) {
    throw Error(dir + "/report.json names no " + key + ": give --map-check-" +
                (std::string(key) == "input" ? "log" : "config"));
  }
  return report[key].get<std::string>();
}

/// The log's scans at the keyframes' stamps, in keyframe order (keyframes are in log order).
std::vector<RangeView> KeyframeViews(const std::string& log, const std::string& keyframes_path,
                                     const Trajectory& keyframes) {
  std::vector<RangeView> views;
  views.reserve(keyframes.size());
  CarmenReader reader(log);
  while (views.size() < keyframes.size()) {
    std::optional<CarmenRecord> record;
    try {
      record = reader.Next();
    } catch (const ParseError&) {
      continue;  // skipped, as `slam2d run` skips it
    }
    if (!record) break;
    const auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr || std::abs(scan->timestamp - keyframes[views.size()].timestamp) > 5e-7) {
      continue;
    }
    views.push_back(MakeRangeView(*scan, std::numeric_limits<double>::infinity()));
  }
  if (views.size() < keyframes.size()) {
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%.6f", keyframes[views.size()].timestamp);
    throw Error(keyframes_path + ":" + std::to_string(views.size() + 2) + ": keyframe " +
                std::to_string(views.size()) + " (stamp " + stamp + ") has no scan in " + log +
                " at that stamp: is this the run's log?");
  }
  return views;
}

}  // namespace

void CheckRunMap(const MapCheckInput& input, nlohmann::json& out, std::ostream& table) {
  namespace fs = std::filesystem;
  const fs::path dir(input.outdir);
  const std::string keyframes_path = (dir / "keyframes.tum").string();
  if (!fs::is_directory(dir) || !fs::exists(keyframes_path)) {
    throw Error(input.outdir + ": not a `slam2d run` output directory (no keyframes.tum)");
  }
  const nlohmann::json report = ReadReport(dir);
  const std::string log = input.log.empty() ? FromReport(report, "input", input.outdir) : input.log;
  std::string config_path =
      input.config.empty() ? FromReport(report, "config", input.outdir) : input.config;
  if (config_path == "defaults") config_path.clear();
  if (!fs::exists(log)) throw Error(log + ": no such log (give --map-check-log)");
  const PipelineConfig config =
      config_path.empty() ? DefaultPipelineConfig() : ReadPipelineConfig(config_path);
  const Trajectory keyframes = ReadTum(keyframes_path);
  const std::vector<RangeView> views = KeyframeViews(log, keyframes_path, keyframes);
  std::vector<ConsistencyKeyframe> in;
  std::vector<double> stamps;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    in.push_back({keyframes[k].timestamp, keyframes[k].pose, &views[k]});
    stamps.push_back(keyframes[k].timestamp);
  }
  const MapConsistency check = CheckMapConsistency(in, config.map_consistency);
  for (const std::string& w : MapConsistencyWarnings(check)) {
    std::cerr << "slam2d eval: warning: " << w << "\n";
  }
  if (!input.png.empty()) {
    const MapImage map = ReadMapYaml((dir / "map.yaml").string());
    WriteMapConsistencyPng(input.png, RowsOf(map), check);
  }
  nlohmann::json& doc = out["map_consistency"];
  doc = MapConsistencyJson(check, stamps);
  doc.update({{"run", input.outdir},
              {"log", log},
              {"config", config_path.empty() ? "defaults" : config_path}});
  table << "map check of " << input.outdir << " (" << keyframes.size() << " keyframes, log " << log
        << "): score " << check.score << ", " << check.contradicted << " of " << check.tested
        << " endpoints contradicted, " << check.regions.size()
        << (check.regions.size() == 1 ? " region" : " regions") << "\n";
  for (const InconsistentRegion& r : check.regions) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "  near (%.2f, %.2f): %.1f m x %.2f m, %zu beams, %zu keyframes hit it, %zu saw "
                  "through it\n",
                  r.centre.x(), r.centre.y(), r.length, r.width, r.beams, r.keyframes.size(),
                  r.viewers.size());
    table << buf;
  }
}

void AddMapCheckOptions(CLI::App& cmd, MapCheckInput& input) {
  cmd.add_option("--map-check", input.outdir,
                 "Check a `slam2d run` output directory's map against its own scans (reads its "
                 "keyframes.tum, report.json and the log; a warning per contradicted region)");
  cmd.add_option("--map-check-log", input.log, "The run's log (default: report.json's input)");
  cmd.add_option("--map-check-config", input.config,
                 "The run's config YAML (default: report.json's config)");
  cmd.add_option("--map-check-png", input.png,
                 "Write the run's map (its map.yaml) with the contradictions drawn over it");
}

}  // namespace slam2d::tools
