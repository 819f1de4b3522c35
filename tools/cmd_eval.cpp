// SPDX-License-Identifier: MIT
// `slam2d eval ESTIMATE (--relations FILE | --gt GT.tum) [--json] [--plot PREFIX]`: scores a
// trajectory against ground truth (and a run directory's loop closures, with --gt). One
// function per mode; each adds a section to the report.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "commands.h"
#include "eval_plots.h"
#include "map_check_input.h"
#if SLAM2D_HAVE_MAP_CHECK
#include "map_check.h"
#endif
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/pose_lookup.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/alignment.h"
#include "slam2d/eval/loop_closure_quality.h"
#include "slam2d/eval/map_quality.h"
#include "slam2d/eval/metrics.h"
#include "slam2d/eval/stamped_graph.h"
#include "slam2d/eval/trajectory_errors.h"

namespace slam2d {
// JSON of the evaluation results, each field under its name (found by nlohmann through ADL).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LoopClosureQuality, closures, scored, correct, partial, unscored,
                                   precision, revisit_keyframes, recalled_keyframes,
                                   keyframe_recall, revisits, recalled_revisits, revisit_recall)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MapQuality, precision, recall, recall_observed, free_correct,
                                   map_occupied, map_free, gt_occupied, gt_occupied_observed,
                                   true_positives, gt_matched, free_matched)
}  // namespace slam2d

namespace slam2d::tools {
namespace {

using nlohmann::json;

constexpr double kDeg = 180.0 / std::numbers::pi;

struct EvalOptions {
  std::string estimate;   ///< TUM file or a `slam2d run` output directory
  std::string relations;  ///< Kümmerle et al. relations file
  std::string gt;         ///< ground-truth TUM trajectory
  bool json = false;
  std::string plot;
  bool allow_outside = false;
  double max_gap_s = std::numeric_limits<double>::infinity();
  bool no_align = false;
  double t_max_diff_s = 0.01;
  double delta = 1.0;
  std::string delta_unit = "f";
  bool all_pairs = false;
  std::string map;     ///< map_server YAML of the map to score
  std::string map_gt;  ///< map_server YAML of the ground-truth raster
  int map_tolerance_cells = 1;
  MapCheckInput map_check;  ///< --map-check: a `slam2d run` output directory to check
};

/// What the modes produce: a JSON object for --json and a text table for people.
struct EvalReport {
  json doc = json::object();
  std::ostringstream table;
};

std::string Fixed(double v, int decimals = 5) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// A TUM file, or `trajectory.tum` inside a `slam2d run` output directory.
std::string ResolveEstimatePath(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    const fs::path tum = fs::path(path) / "trajectory.tum";
    if (!fs::exists(tum)) {
      throw Error(
          path +
          " is a directory without trajectory.tum (expected a `slam2d run` output directory)");
    }
    return tum.string();
  }
  if (!fs::exists(path)) throw Error(path + ": no such file");
  return path;
}

Trajectory ReadTrajectoryOrExplain(const std::string& path, const char* role) {
  Trajectory t;
  try {
    t = ReadTum(path);
  } catch (const ParseError& e) {
    throw Error(std::string(e.what()) + " (the " + role +
                " must be a TUM trajectory: `stamp x y z qx qy qz qw` per line)");
  }
  if (t.empty()) throw Error(path + ": the " + std::string(role) + " holds no poses");
  return t;
}

json MeanStdJson(const MeanStd& s) { return {{"mean", s.mean}, {"std", s.std}}; }

json StatsJson(const ErrorStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse}};
}

void StatsTable(std::ostream& os, const ErrorStatistics& t, const ErrorStatistics& r) {
  os << "                      rmse       mean     median        std        min        max\n";
  auto row = [&](const char* name, const ErrorStatistics& s) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %-12s %10.5f %10.5f %10.5f %10.5f %10.5f %10.5f\n", name,
                  s.rmse, s.mean, s.median, s.std, s.min, s.max);
    os << buf;
  };
  row("trans (m)", t);
  row("rot (deg)", r);
}

// ---- Relations metric (Kümmerle et al. 2009, as Cartographer's compute_relations_metrics) ----
RelationsMetric EvalRelations(const EvalOptions& o, const Trajectory& estimate,
                              EvalReport& report) {
  std::vector<Relation> relations;
  try {
    relations = ReadRelations(o.relations);
  } catch (const ParseError& e) {
    throw Error(std::string(e.what()) +
                " (a relations file has `t1 t2 x y z roll pitch yaw` per line)");
  }
  if (relations.empty()) throw Error(o.relations + ": no relations in the file");
  const RelationsMetric m = ComputeRelationsMetric(estimate, relations, {.max_gap_s = o.max_gap_s});
  const PoseLookup range(estimate);
  if (m.outside > 0) {
    const Relation& first = relations[m.outside_indices.front()];
    std::ostringstream msg;
    msg.precision(16);
    msg << m.outside << " of " << m.count << " relations in " << o.relations
        << " have a timestamp outside the estimate (stamps " << range.frontStamp() << " .. "
        << range.backStamp();
    if (std::isfinite(o.max_gap_s))
      msg << ", or between poses more than " << o.max_gap_s << " s apart";
    msg << "; first: " << first.t1 << " " << first.t2 << ")";
    if (m.scored == 0 || !o.allow_outside) {
      throw Error(msg.str() + (m.scored == 0
                                   ? "; none can be scored: is this the relations file of this log?"
                                   : "; pass --allow-outside to score the others"));
    }
    std::cerr << "slam2d eval: warning: " << msg.str() << "; they are skipped\n";
  }
  if (m.scored < 2) std::cerr << "slam2d eval: warning: std needs at least 2 scored relations\n";

  report.doc["relations"] = {
      {"file", o.relations},
      {"count", m.count},
      {"scored", m.scored},
      {"outside", m.outside},
      {"outside_handling", "skipped"},
      {"interpolated", m.interpolated},
      {"translation_m",
       {{"abs", MeanStdJson(m.translation_abs_m)}, {"squared", MeanStdJson(m.translation_sq_m2)}}},
      {"rotation_deg",
       {{"abs", MeanStdJson(m.rotation_abs_deg)}, {"squared", MeanStdJson(m.rotation_sq_deg2)}}},
  };
  auto& t = report.table;
  t << "relations " << o.relations << ": " << m.count << " relations, " << m.scored << " scored, "
    << m.outside << " outside (skipped), " << m.interpolated << " with an interpolated pose\n"
    << "  (mean +/- sample std; error E = (p1^-1 p2) rel^-1, as Cartographer's "
       "compute_relations_metrics)\n"
    << "  abs translational error " << Fixed(m.translation_abs_m.mean) << " +/- "
    << Fixed(m.translation_abs_m.std) << " m\n"
    << "  sqr translational error " << Fixed(m.translation_sq_m2.mean) << " +/- "
    << Fixed(m.translation_sq_m2.std) << " m^2\n"
    << "  abs rotational error    " << Fixed(m.rotation_abs_deg.mean) << " +/- "
    << Fixed(m.rotation_abs_deg.std) << " deg\n"
    << "  sqr rotational error    " << Fixed(m.rotation_sq_deg2.mean) << " +/- "
    << Fixed(m.rotation_sq_deg2.std) << " deg^2\n";
  return m;
}

// ---- ATE and RPE against a ground-truth trajectory (evo_ape / evo_rpe definitions) ----
AteResult EvalGroundTruth(const EvalOptions& o, const Trajectory& estimate, const Trajectory& gt,
                          EvalReport& report) {
  const AteResult ate =
      ComputeAte(estimate, gt, {.align = !o.no_align, .max_dt_s = o.t_max_diff_s});
  report.doc["ate"] = {
      {"file", o.gt},
      {"aligned", !o.no_align},
      {"t_max_diff_s", o.t_max_diff_s},
      {"estimate_poses", ate.estimate_poses},
      {"gt_poses", ate.ground_truth_poses},
      {"pairs", ate.pairs.size()},
      {"alignment",
       {{"x", ate.T_gt_est.x()}, {"y", ate.T_gt_est.y()}, {"theta", ate.T_gt_est.theta()}}},
      {"translation_m", StatsJson(ate.translation)},
      {"rotation_deg", StatsJson(ate.rotation)},
  };
  const bool metres = o.delta_unit == "m";
  const RpeResult rpe = ComputeRpe(estimate, gt,
                                   {.delta = o.delta,
                                    .unit = metres ? DeltaUnit::kMeters : DeltaUnit::kFrames,
                                    .all_pairs = o.all_pairs,
                                    .max_dt_s = o.t_max_diff_s});
  report.doc["rpe"] = {
      {"delta", o.delta},
      {"delta_unit", metres ? "m" : "frames"},
      {"all_pairs", o.all_pairs},
      {"pairs", rpe.index_pairs.size()},
      {"translation_m", StatsJson(rpe.translation)},
      {"rotation_deg", StatsJson(rpe.rotation)},
  };
  auto& t = report.table;
  t << "ate vs " << o.gt << ": " << ate.pairs.size() << " associated poses (of "
    << ate.estimate_poses << " estimated, " << ate.ground_truth_poses
    << " ground truth; |dt| <= " << o.t_max_diff_s << " s), "
    << (o.no_align ? "not aligned" : "SE(2)-aligned (Umeyama)") << "\n";
  if (!o.no_align) {
    t << "  alignment T_gt_est: x " << Fixed(ate.T_gt_est.x()) << " m, y "
      << Fixed(ate.T_gt_est.y()) << " m, theta " << Fixed(ate.T_gt_est.theta() * kDeg) << " deg\n";
  }
  StatsTable(t, ate.translation, ate.rotation);
  t << "rpe: delta " << o.delta << (metres ? " m" : " frames") << (o.all_pairs ? ", all pairs" : "")
    << ", " << rpe.index_pairs.size() << " pairs\n";
  StatsTable(t, rpe.translation, rpe.rotation);
  if (rpe.index_pairs.empty()) std::cerr << "slam2d eval: warning: no RPE pairs for this delta\n";
  return ate;
}

// ---- Loop-closure precision and recall of a `slam2d run` directory against --gt ----
void EvalLoopClosures(const EvalOptions& o, const Trajectory& gt, EvalReport& report) {
  namespace fs = std::filesystem;
  const fs::path dir(o.estimate);
  if (!fs::is_directory(dir) || !fs::exists(dir / "graph.g2o")) return;
  const std::string graph_path = (dir / "graph.g2o").string();
  const std::string keyframes_path = (dir / "keyframes.tum").string();
  if (!fs::exists(keyframes_path)) {
    if (Output().quiet) return;
    std::cerr << "slam2d eval: note: " << dir.string()
              << " has no keyframes.tum (a run from an older slam2d): loop closures not scored\n";
    return;
  }
  const LoopClosureQualityOptions lo;
  const LoopClosureQuality q =
      EvaluateLoopClosures(ReadStampedGraph(graph_path, keyframes_path), gt, lo);
  json incorrect = json::array();
  for (const IncorrectClosure& c : q.incorrect) {
    incorrect.push_back({{"from", c.from.value},
                         {"to", c.to.value},
                         {"translation_error_m", c.translation_error},
                         {"rotation_error_deg", c.rotation_error * kDeg},
                         {"partial", c.partial}});
  }
  json doc = q;  // the counts and ratios, under their field names
  doc.update({{"graph", graph_path},
              {"keyframes", keyframes_path},
              {"max_translation_error_m", lo.max_translation_error},
              {"max_rotation_error_deg", lo.max_rotation_error * kDeg},
              {"unconstrained_std_m", lo.unconstrained_std},
              {"revisit_radius_m", lo.revisit_radius},
              {"revisit_max_angle_deg", lo.revisit_max_angle * kDeg},
              {"min_path_distance_m", lo.min_path_distance},
              {"recall_window_keyframes", lo.recall_window},
              {"incorrect", incorrect}});
  report.doc["loop_closures"] = doc;
  report.table << "loop closures vs " << o.gt << ": " << q << "\n";
}

// ---- Map quality (`--map MAP.yaml --map-gt GT.yaml`) ----
void EvalMap(const EvalOptions& o, EvalReport& report) {
  if (o.map_gt.empty()) throw CLI::ValidationError("slam2d eval", "--map needs --map-gt GT.yaml");
  const MapImage map = ReadMapYaml(o.map);
  const MapImage gt = ReadMapYaml(o.map_gt);
  MapQualityOptions mq;
  mq.tolerance_cells = o.map_tolerance_cells;
  const MapQuality q = CompareMaps(map, gt, mq);
  json doc = q;
  doc.update({{"map", o.map}, {"map_gt", o.map_gt}, {"tolerance_cells", mq.tolerance_cells}});
  report.doc["map"] = doc;
  report.table << "map " << o.map << " vs " << o.map_gt << " (tolerance " << mq.tolerance_cells
               << " cell): " << q << "\n";
}

void Run(const EvalOptions& o) {
  if (o.relations.empty() && o.gt.empty() && o.map.empty() && o.map_check.outdir.empty()) {
    throw CLI::ValidationError("slam2d eval",
                               "give --relations FILE, --gt GT.tum, --map MAP.yaml --map-gt "
                               "GT.yaml or --map-check OUTDIR");
  }
  if (!(o.t_max_diff_s >= 0.0)) throw Error("--t-max-diff must be >= 0");
  if (!(o.max_gap_s > 0.0)) throw Error("--max-gap must be > 0");
  EvalReport report;
  std::vector<std::string> plots;
  if (!o.relations.empty() || !o.gt.empty()) {
    if (o.estimate.empty()) throw CLI::ValidationError("slam2d eval", "ESTIMATE is required");
    const std::string est_path = ResolveEstimatePath(o.estimate);
    const Trajectory estimate = ReadTrajectoryOrExplain(est_path, "estimate");
    report.doc["estimate"] = {{"file", est_path}, {"poses", estimate.size()}};
    report.table << "estimate " << est_path << ": " << estimate.size() << " poses\n";

    std::optional<RelationsMetric> relations;
    if (!o.relations.empty()) relations = EvalRelations(o, estimate, report);
    EvalPlotInput plot{.estimate = &estimate, .aligned = !o.no_align};
    Trajectory gt;
    std::optional<AteResult> ate;
    if (!o.gt.empty()) {
      gt = ReadTrajectoryOrExplain(ResolveEstimatePath(o.gt), "ground truth");
      ate = EvalGroundTruth(o, estimate, gt, report);
      EvalLoopClosures(o, gt, report);
      plot.ground_truth = &gt;
      plot.ate = &*ate;
    }
    if (!o.plot.empty()) {
      const std::optional<MapImage> map = ate ? PlotMap(o.map, o.estimate) : std::nullopt;
      plot.map = map ? &*map : nullptr;
      plot.relations = relations ? &*relations : nullptr;
      plots = WriteEvalPlots(PlotPrefix(o.plot), plot);
    }
  }
  if (!o.map.empty() && !(o.map_gt.empty() && !o.plot.empty())) EvalMap(o, report);
#if SLAM2D_HAVE_MAP_CHECK
  if (!o.map_check.outdir.empty()) CheckRunMap(o.map_check, report.doc, report.table);
#endif

  if (o.json) {
    std::cout << report.doc.dump(2) << "\n";
  } else {
    std::cout << report.table.str();
    if (!Output().quiet) {
      for (const std::string& p : plots) std::cout << "plot written to " << p << "\n";
    }
  }
}

}  // namespace

void RegisterEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd =
      app.add_subcommand("eval", "Score a trajectory against ground truth (relations, ATE, RPE)");
  cmd->add_option("ESTIMATE", options->estimate,
                  "Estimated trajectory (TUM) or a `slam2d run` output directory");
  cmd->add_option("--relations", options->relations,
                  "Kümmerle et al. relations file (t1 t2 x y z roll pitch yaw)");
  cmd->add_option("--gt", options->gt,
                  "Ground-truth trajectory (TUM) for ATE and RPE, and for a run directory the "
                  "loop closures' precision and recall");
  cmd->add_flag("--json", options->json, "Print the results as JSON instead of a table");
  cmd->add_option(
      "--plot", options->plot,
      "Write figures (PNG and SVG) as PREFIX_trajectory and PREFIX_error (with --gt: "
      "the trajectories over the map, the error over time) and PREFIX_relations "
      "(with --relations: a histogram of the errors); a .png or .svg ending is dropped");
  cmd->add_flag(
      "--allow-outside", options->allow_outside,
      "Skip (and count) relations whose stamps lie outside the estimate instead of failing");
  cmd->add_option(
      "--max-gap", options->max_gap_s,
      "Interpolate a relation stamp only between poses at most this many s apart (default: any)");
  cmd->add_flag("--no-align", options->no_align, "ATE without the SE(2) Umeyama alignment");
  cmd->add_option("--t-max-diff", options->t_max_diff_s,
                  "Timestamp association tolerance for --gt, s")
      ->capture_default_str();
  cmd->add_option("--delta", options->delta, "RPE delta (frames or metres, see --delta-unit)")
      ->capture_default_str();
  cmd->add_option("--delta-unit", options->delta_unit, "RPE delta unit: f (frames) or m (metres)")
      ->check(CLI::IsMember({"f", "m"}))
      ->capture_default_str();
  cmd->add_flag("--all-pairs", options->all_pairs,
                "RPE over all pairs at the delta, not consecutive ones");
  cmd->add_option("--map", options->map,
                  "Map to score (map_server YAML), needs --map-gt; with --plot, the "
                  "map drawn beneath the trajectories (default: a run directory's map.yaml)");
  cmd->add_option("--map-gt", options->map_gt, "Ground-truth map raster (map_server YAML)");
  cmd->add_option("--map-tolerance", options->map_tolerance_cells,
                  "Occupied cells match within this many cells")
      ->capture_default_str();
#if SLAM2D_HAVE_MAP_CHECK
  AddMapCheckOptions(*cmd, options->map_check);
#endif
  cmd->callback([options] { Run(*options); });
}

}  // namespace slam2d::tools
