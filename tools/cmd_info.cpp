// SPDX-License-Identifier: MIT
// `slam2d info FILE`: what a log or a pose graph holds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "commands.h"
#include "slam2d/bag/bag_summary.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/line_reader.h"

namespace slam2d::tools {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

bool LooksLikeGraph(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".g2o", ".g2o.gz", ".graph", ".graph.gz", ".toro"}) {
    const std::string e(ext);
    if (name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) return true;
  }
  LineReader lines(path);
  std::string line;
  while (lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.empty() || f[0].front() == '#') continue;
    return f[0] == "VERTEX_SE2" || f[0] == "EDGE_SE2" || f[0] == "VERTEX2" || f[0] == "EDGE2" ||
           f[0] == "ODOMETRY" || f[0] == "FIX";
  }
  return false;
}

nlohmann::json LogInfo(const std::string& path) {
  CarmenReader reader(path);
  std::map<std::string, std::size_t> scans_by_type;
  std::map<std::size_t, std::size_t> beams;
  std::size_t odometry = 0, truepos = 0, params = 0, no_return = 0, readings = 0;
  double first = INFINITY, last = -INFINITY, fov = 0.0, max_reading = 0.0;
  std::size_t backwards = 0;
  double prev_scan_stamp = -INFINITY;
  auto stamp = [&](double t) {
    first = std::min(first, t);
    last = std::max(last, t);
  };
  while (auto record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) {
      ++scans_by_type[scan->sensor];
      ++beams[scan->ranges.size()];
      fov = std::max(fov, scan->fieldOfView());
      for (float r : scan->ranges) {
        ++readings;
        if (!IsValidReading(*scan, r)) ++no_return;
        if (std::isfinite(r)) max_reading = std::max(max_reading, static_cast<double>(r));
      }
      if (scan->timestamp < prev_scan_stamp) ++backwards;
      prev_scan_stamp = scan->timestamp;
      stamp(scan->timestamp);
    } else if (auto* odom = std::get_if<OdometryRecord>(&*record)) {
      ++odometry;
      stamp(odom->timestamp);
    } else if (auto* tp = std::get_if<TruePoseRecord>(&*record)) {
      ++truepos;
      stamp(tp->timestamp);
    } else {
      ++params;
    }
  }
  nlohmann::json j;
  j["file"] = path;
  j["type"] = "carmen_log";
  std::size_t total = 0;
  for (const auto& [type, n] : scans_by_type) {
    j["scans"][type] = n;
    total += n;
  }
  j["scans_total"] = total;
  for (const auto& [n, count] : beams) j["beams_per_scan"][std::to_string(n)] = count;
  j["field_of_view_deg"] = fov * kRadToDeg;
  j["max_range_m"] = reader.flaserMaxRange();
  j["max_reading_m"] = max_reading;
  j["no_return_readings"] = no_return;
  j["readings"] = readings;
  j["odometry_records"] = odometry;
  j["truepos_records"] = truepos;
  j["param_records"] = params;
  j["skipped_lines"] = reader.skippedLines();
  j["scan_timestamps_backwards"] = backwards;
  if (std::isfinite(first)) {
    j["first_timestamp"] = first;
    j["last_timestamp"] = last;
    j["duration_s"] = last - first;
  }
  return j;
}

nlohmann::json GraphInfo(const std::string& path) {
  const GraphReadResult r = ReadGraph(path);
  const PoseGraph& g = r.graph;
  std::map<std::string, std::size_t> kinds;
  for (const Edge& e : g.edges()) ++kinds[std::string(ToString(e.kind))];
  const auto components = g.ConnectedComponents();
  nlohmann::json j;
  j["file"] = path;
  j["type"] = "pose_graph";
  j["format"] = ToString(r.format);
  j["vertices"] = g.numNodes();
  j["vertices_in_file"] = r.has_vertices;
  j["edges"] = g.numEdges();
  for (const auto& [k, n] : kinds) j["edges_by_kind"][k] = n;
  j["fixed_vertices"] = g.fixed().size();
  j["connected_components"] = components.size();
  j["largest_component"] = components.empty() ? 0 : components.front().size();
  return j;
}

nlohmann::json BagInfo(const std::string& path, const BagSummary& b) {
  nlohmann::json j;
  j["file"] = path;
  j["type"] = ToString(b.format);
  double first = INFINITY, last = -INFINITY;
  for (const BagTopicSummary& t : b.topics) {
    nlohmann::json& topic = j["topics"][t.topic];
    topic["type"] = t.type;
    topic["count"] = t.count;
    topic["rate_hz"] = t.rate_hz;
    if (!t.frame.empty()) topic["frame"] = t.frame;
    if (t.count != 0) {
      first = std::min(first, t.first_s);
      last = std::max(last, t.last_s);
    }
  }
  if (std::isfinite(first)) {
    j["first_timestamp"] = first;
    j["last_timestamp"] = last;
    j["duration_s"] = last - first;
  }
  j["tf_tree"] = nlohmann::json::array();
  for (const BagTfEdge& e : b.tf_edges) {
    j["tf_tree"].push_back(
        e.parent + " -> " + e.child +
        (e.moving ? " (moving, " + std::to_string(e.samples) + ")" : " (static)"));
  }
  if (b.tf_conflicts != 0) j["tf_conflicting_parents"] = b.tf_conflicts;
  return j;
}

void PrintBag(const std::string& path, const nlohmann::json& j, const BagSummary& b) {
  std::cout << path << "\n  type " << j["type"].get<std::string>();
  if (j.contains("duration_s")) {
    std::cout << std::fixed << std::setprecision(3) << ", " << j["duration_s"].get<double>()
              << " s from " << std::setprecision(6) << j["first_timestamp"].get<double>();
  }
  std::cout << "\n  topics:\n";
  for (const auto& [name, t] : j["topics"].items()) {
    std::cout << "    " << std::left << std::setw(20) << name << " " << std::setw(24)
              << t["type"].get<std::string>() << std::right << std::setw(8)
              << t["count"].get<std::size_t>() << " msgs " << std::setprecision(2) << std::setw(8)
              << t["rate_hz"].get<double>() << " Hz"
              << (t.contains("frame") ? "  frame " + t["frame"].get<std::string>() : "") << "\n";
  }
  std::cout << "  tf tree:\n";
  std::istringstream tree(FormatTfTree(b.tf_edges));
  for (std::string line; std::getline(tree, line);) std::cout << "    " << line << "\n";
}

void PrintTable(const nlohmann::json& j) {
  std::cout << std::fixed;
  for (const auto& [key, value] : j.items()) {
    std::cout << "  " << std::left << std::setw(28) << key << " ";
    if (value.is_object()) {
      bool first = true;
      for (const auto& [k, v] : value.items()) {
        std::cout << (first ? "" : ", ") << k << ": " << v.dump();
        first = false;
      }
      std::cout << "\n";
    } else if (value.is_number_float()) {
      std::cout << std::setprecision(6) << value.get<double>() << "\n";
    } else {
      std::cout << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
    }
  }
}

}  // namespace

void RegisterInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info", "Print what a CARMEN log, a ROS bag or a g2o/TORO pose graph holds");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *file,
                  "CARMEN log (.clf/.log/.gfs.log, optionally .gz), ROS bag or pose graph")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_flag("--json", *json, "Machine-readable JSON output");
  cmd->callback([file, json] {
    if (DetectLogFormat(*file) != LogFormat::kCarmen) {
      const BagSummary b = SummarizeBag(*file);
      const nlohmann::json j = BagInfo(*file, b);
      if (*json) {
        std::cout << j.dump(2) << "\n";
      } else {
        PrintBag(*file, j, b);
      }
      return;
    }
    const nlohmann::json j = LooksLikeGraph(*file) ? GraphInfo(*file) : LogInfo(*file);
    if (*json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << *file << "\n";
      PrintTable(j);
    }
  });
}

}  // namespace slam2d::tools
