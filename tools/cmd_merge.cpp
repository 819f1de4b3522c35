// SPDX-License-Identifier: MIT
// `slam2d merge A B -o OUTDIR`: two sessions mapped from unknown starts, joined and optimised.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "commands.h"
#include "run_outputs.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/session_merge.h"
#include "slam2d/session/session_io.h"

namespace slam2d::tools {
namespace {

struct MergeArgs {
  std::string a, b, out;
  double resolution = MapOutputOptions{}.resolution;
  bool no_map = false;
};

/// The keyframes of one input session, in the merged frame (keyframes_a.tum, keyframes_b.tum).
Trajectory KeyframesOf(const Session& merged, std::size_t first, std::size_t last) {
  Trajectory t;
  for (std::size_t k = first; k < last; ++k) {
    t.push_back({merged.keyframes[k].timestamp, merged.keyframes[k].pose});
  }
  return t;
}

nlohmann::json PoseJson(const Pose2& p) {
  return {{"x", p.x()}, {"y", p.y()}, {"theta", p.theta()}};
}

nlohmann::json Report(const MergeArgs& a, const SessionMerge& m, std::size_t keyframes_a,
                      std::size_t keyframes_b, double wall_s) {
  nlohmann::json j;
  j["a"] = a.a;
  j["b"] = a.b;
  j["keyframes_a"] = keyframes_a;
  j["keyframes_b"] = keyframes_b;
  j["b_node_id_offset"] = m.b_id_offset;
  j["T_a_b"] = PoseJson(m.T_a_b);
  j["global_searches"] = m.global_searches;
  j["placements_unambiguous"] = m.placements;
  j["placements_agreeing"] = m.agreeing;
  j["inter_session_closures"] = m.closures.size();
  j["optimization"] = {{"iterations", m.summary.iterations},
                       {"converged", m.summary.converged},
                       {"initial_chi2", m.summary.initial_chi2},
                       {"final_chi2", m.summary.final_chi2}};
  j["time_s"] = wall_s;
  return j;
}

void WriteKeyframeMap(const std::string& out, const Session& s, const SessionMerge& m,
                      const MergeArgs& a) {
  MapOutputOptions o;
  o.resolution = a.resolution;
  std::vector<Eigen::Vector2d> path;
  for (const SessionKeyframe& k : s.keyframes) path.push_back(k.pose.translation());
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> links;
  std::unordered_map<NodeId, std::size_t> index;
  for (std::size_t k = 0; k < s.keyframes.size(); ++k) index.emplace(s.keyframes[k].id, k);
  const auto at = [&](NodeId id) { return s.keyframes[index.at(id)].pose.translation(); };
  for (const InterSessionClosure& c : m.closures) links.emplace_back(at(c.a), at(c.b));
  WriteMaps(
      out, s.keyframes.size(),
      [&](std::size_t i, LaserScan& scan, Pose2& pose) {
        scan = ScanOfView(s.keyframes[i].view);
        pose = s.keyframes[i].pose;
      },
      path, links, o);
}

void Merge(const MergeArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const Session sa = ReadSession(a.a);
  const Session sb = ReadSession(a.b);
  const SessionMerge m = MergeSessions(sa, sb);  // throws before anything is written
  const Session& s = m.merged;
  const std::filesystem::path out(a.out);
  std::filesystem::create_directories(out);
  WriteSession((out / "session.slam2d").string(), s);
  WriteG2o((out / "graph.g2o").string(), m.graph);
  WriteTum((out / "keyframes_a.tum").string(), KeyframesOf(s, 0, sa.keyframes.size()));
  WriteTum((out / "keyframes_b.tum").string(),
           KeyframesOf(s, sa.keyframes.size(), s.keyframes.size()));
  if (!a.no_map) WriteKeyframeMap(out.string(), s, m, a);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json report = Report(a, m, sa.keyframes.size(), sb.keyframes.size(), wall_s);
  WriteFileAtomically((out / "report.json").string(),
                      [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  if (Output().quiet) return;
  std::cout << "slam2d merge: " << sa.keyframes.size() << " + " << sb.keyframes.size()
            << " keyframes, " << m.agreeing << " of " << m.global_searches
            << " global placements agreeing, " << m.closures.size()
            << " inter-session closures; B in A's frame at " << std::fixed << std::setprecision(3)
            << m.T_a_b.x() << ", " << m.T_a_b.y() << ", " << m.T_a_b.theta() << "; "
            << std::setprecision(2) << wall_s << " s\n  outputs in " << a.out
            << ": session.slam2d graph.g2o keyframes_a.tum keyframes_b.tum"
            << (a.no_map ? "" : " map.pgm map.yaml map.png") << " report.json\n";
}

}  // namespace

void RegisterMergeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "merge", "Merge two sessions mapped from unknown starts into one (graph, map, session)");
  auto a = std::make_shared<MergeArgs>();
  cmd->add_option("A", a->a, "session.slam2d whose map frame the result keeps")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("B", a->b, "session.slam2d to place in A's map")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->out, "Output directory (created if needed)")->required();
  cmd->add_option("--resolution", a->resolution, "Map resolution, m per cell")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--no-map", a->no_map, "Skip the occupancy-grid outputs");
  cmd->callback([a] { Merge(*a); });
}

}  // namespace slam2d::tools
