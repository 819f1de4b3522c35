// SPDX-License-Identifier: MIT
#include "pipeline_config_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <sstream>
#include <variant>
#include <vector>

#include "slam2d/core/error.h"

namespace slam2d::tools {
namespace {

using Value =
    std::variant<double*, int*, bool*, std::size_t*, RobustKernel*, Solver*, FactorMethod*>;

struct Entry {
  std::string section;
  std::string key;
  Value value;
  std::string meaning;
  double min = -INFINITY;  // inclusive bounds for numbers
  double max = INFINITY;
};

/// A correlative search's likelihood field (`what`: whose search, for the meaning line).
std::vector<Entry> GridEntries(const std::string& section, LikelihoodGridOptions& g, const std::string& what) {
  return {
      {section, "grid_resolution", &g.resolution, "m; likelihood field cell " + what, 0.005, 1},
      {section, "grid_sigma", &g.sigma, "m; likelihood field blur", 0.005, 1},
  };
}

/// The keys of one ICP options section (tracking_icp and loop_icp share them).
std::vector<Entry> IcpEntries(const std::string& section, IcpOptions& i) {
  return {
      {section, "max_iterations", &i.max_iterations, "ICP iteration cap", 1, 1000},
      {section, "max_correspondence_distance", &i.max_correspondence_distance, "m; initial correspondence gate", 0.001, 100},
      {section, "min_correspondence_distance", &i.min_correspondence_distance, "m; the gate never shrinks below this", 0.001, 100},
      {section, "trim_fraction", &i.trim_fraction, "keep this fraction of closest pairs", 0.05, 1},
      {section, "kernel_scale", &i.kernel_scale, "m; Huber scale of the point residuals", 1e-4, 10},
      {section, "min_inlier_ratio", &i.min_inlier_ratio, "below this overlap a match counts as failed", 0, 1},
      {section, "degeneracy_ratio", &i.degeneracy_ratio, "translation information ratio above which a match is degenerate", 1, 1e12},
      {section, "min_residual_std", &i.min_residual_std, "m; floor of the residual std scaling the information", 1e-5, 1},
      {section, "point_to_line_iterations", &i.point_to_line_iterations, "point-to-line Gauss-Newton iterations polishing the converged pose (0 = off)", 0, 1000},
      {section, "point_to_point_weight", &i.point_to_point_weight, "weight of the point-to-point error in that polish (holds the pose along walls)", 0, 1e6},
  };
}

std::vector<Entry> Entries(PipelineConfig& c) {
  auto& p = c.preprocess;
  auto& kf = c.keyframes;
  auto& lm = c.local_map;
  auto& on = c.odometry_noise;
  auto& mn = c.match_noise;
  auto& lc = c.loop_closure;
  auto& o = c.optimizer;
  std::vector<Entry> entries = {
      {"input", "max_time_gap", &c.input.max_time_gap, "s; a longer forward step between scans is reported as a time gap", 0, 1e9},
      {"input", "min_return_fraction", &c.input.min_return_fraction, "scans with returns on fewer of their beams are reported as sparse", 0, 1},
      {"preprocess", "min_range", &p.min_range, "m; shorter readings are dropped", 0, 1e3},
      {"preprocess", "max_range", &p.max_range, "m; longer and 'no return' readings are dropped", 0, 1e3},
      {"preprocess", "voxel_size", &p.voxel_size, "m; voxel filter edge (0 = off)", 0, 10},
      {"preprocess", "isolated_min_neighbors", &p.isolated_min_neighbors, "drop points with fewer neighbours (0 = off)", 0, 1e3},
      {"preprocess", "isolated_radius", &p.isolated_radius, "m; neighbourhood of the isolated-point filter", 0, 10},
      {"keyframes", "min_translation", &kf.min_translation, "m moved since the last keyframe for a new one", 0, 100},
      {"keyframes", "min_rotation", &kf.min_rotation, "rad turned since the last keyframe for a new one", 0, 7},
      {"local_map", "keyframes", &lm.keyframes, "recent keyframes merged into the tracking map", 1, 1000},
      {"local_map", "voxel_size", &lm.voxel_size, "m; voxel filter of the merged local map (0 = off)", 0, 10},
      {"odometry_noise", "translation_noise", &on.translation_noise, "m of std per m travelled", 0, 10},
      {"odometry_noise", "rotation_noise", &on.rotation_noise, "rad of std per rad turned", 0, 10},
      {"odometry_noise", "translation_rotation_noise", &on.translation_rotation_noise, "rad of std per m travelled", 0, 10},
      {"odometry_noise", "translation_floor", &on.translation_floor, "m; std added to every increment", 1e-6, 10},
      {"odometry_noise", "rotation_floor", &on.rotation_floor, "rad; std added to every increment", 1e-6, 10},
      {"match_noise", "translation", &mn.translation, "m; model-error std added to every scan match", 0, 10},
      {"match_noise", "rotation", &mn.rotation, "rad; model-error std added to every scan match", 0, 10},
      {"loop_closure", "enabled", &lc.enabled, "search for loop closures at all"},
      {"loop_closure", "base_radius", &lc.base_radius, "m; search radius with no uncertainty", 0, 1e3},
      {"loop_closure", "uncertainty_scale", &lc.uncertainty_scale, "scale of the marginal covariance used for search and gating", 0.01, 1e4},
      {"loop_closure", "accept_degenerate", &lc.accept_degenerate, "keep corridor closures without their axis (false: reject them)"},
      {"loop_closure", "chain_gate", &lc.chain_gate, "gate a candidate with the keyframe chain's covariance from it where smaller than the marginal"},
      {"loop_closure", "sigma_scale", &lc.sigma_scale, "radius grows by this many position sigmas", 0, 100},
      {"loop_closure", "max_radius", &lc.max_radius, "m; upper bound of the search radius", 0, 1e3},
      {"loop_closure", "min_path_distance", &lc.min_path_distance, "m along the path: closer keyframes are the recent chain", 0, 1e4},
      {"loop_closure", "max_candidates", &lc.max_candidates, "candidates verified per keyframe", 0, 1000},
      {"loop_closure", "submap_radius", &lc.submap_radius, "m; candidate submap points within this of the candidate", 0.5, 1e3},
      {"loop_closure", "skip_after_closure", &lc.skip_after_closure, "keyframes before a closed traversal is verified again", 0, 1000},
      {"loop_closure", "submap_half_width", &lc.submap_half_width, "keyframes each side of a candidate in its submap", 0, 100},
      {"loop_closure", "min_inlier_ratio", &lc.min_inlier_ratio, "accept only above this ICP overlap", 0, 1},
      {"loop_closure", "max_rmse", &lc.max_rmse, "m; accept only below this ICP RMSE", 0, 10},
      {"loop_closure", "chi2_gate", &lc.chi2_gate, "Mahalanobis^2 gate against the graph (3 dof)", 0, 1e9},
      {"loop_closure", "icp_only_sigma", &lc.icp_only_sigma, "m; below this position sigma ICP alone verifies", 0, 100},
      {"loop_closure", "icp_only_sigma_theta", &lc.icp_only_sigma_theta, "rad; below this heading sigma ICP alone verifies", 0, 7},
      {"loop_closure", "window_sigmas", &lc.window_sigmas, "correlative search window in sigmas", 0, 100},
      {"loop_closure", "min_linear_window", &lc.min_linear_window, "m; smallest correlative window (half width)", 0, 100},
      {"loop_closure", "max_linear_window", &lc.max_linear_window, "m; largest correlative window (half width)", 0, 100},
      {"loop_closure", "min_angular_window", &lc.min_angular_window, "rad; smallest heading window (half width)", 0, 3.2},
      {"loop_closure", "max_angular_window", &lc.max_angular_window, "rad; largest heading window (half width)", 0, 3.2},
      {"loop_closure", "min_correlative_score", &lc.min_correlative_score, "accept a correlative match above this score", 0, 1},
      {"loop_closure", "ambiguity_distance", &lc.ambiguity_distance, "m; a second correlative peak this far from the best makes the match ambiguous (0 = no test)", 0, 100},
      {"loop_closure", "ambiguity_ratio", &lc.ambiguity_ratio, "the second peak is ambiguous at this fraction of the best score", 0, 1},
      {"loop_closure", "refine_radius", &lc.refine_radius, "m; dense ICP refinement radius after the online pass (0 = off)", 0, 100},
      {"loop_closure", "refine_stride", &lc.refine_stride, "refine every n-th keyframe", 1, 1000},
      {"loop_closure", "refine_max_correction", &lc.refine_max_correction, "m; largest correction a refinement closure may make", 0, 100},
      {"loop_closure", "refine_max_correction_theta", &lc.refine_max_correction_theta, "rad; largest heading correction of a refinement closure", 0, 3.2},
      {"loop_closure", "kernel", &lc.kernel, "robust kernel on loop closures: none|huber|cauchy|dcs[:param]"},
      {"optimizer", "solver", &o.solver, "gn|lm, used on each loop closure"},
      {"optimizer", "max_iterations", &o.max_iterations, "iterations per re-optimisation", 1, 1000},
      {"optimizer", "relative_chi2_tolerance", &o.relative_chi2_tolerance, "stop on this relative decrease", 0, 1},
      {"optimizer", "step_tolerance", &o.step_tolerance, "stop on a step below this", 0, 1},
      {"optimizer", "factor", &o.factor_method, "auto|block|simplicial|supernodal: the sparse Cholesky (block: slam2d's 3x3-block one; the others CHOLMOD's)"},
      {"optimizer", "reuse_factor_below_step", &o.reuse_factor_below_step, "after a step below this, solve by PCG on the previous factor first (0 = never)", 0, 1e6},
      {"optimizer", "final_iterations", &c.final_iterations, "LM iterations of the final optimisation", 0, 1000},
  };
  // The loop-closure grid after the ambiguity test, as before.
  const auto amb = std::find_if(entries.begin(), entries.end(), [](const Entry& e) { return e.key == "ambiguity_ratio"; });
  const std::vector<Entry> loop_grid = GridEntries("loop_closure", lc.grid, "of the correlative search");
  entries.insert(amb + 1, loop_grid.begin(), loop_grid.end());
  // The ICP sections (and tracking's re-search) print after local_map, as before.
  const auto at = std::find_if(entries.begin(), entries.end(), [](const Entry& e) { return e.section == "odometry_noise"; });
  const std::ptrdiff_t pos = at - entries.begin();
  std::vector<Entry> icp = IcpEntries("tracking_icp", c.tracking_icp);
  auto& tr = c.tracking_recovery;
  const std::vector<Entry> recovery = {
      {"tracking_recovery", "enabled", &tr.enabled, "search a poor tracking match again with the correlative matcher"},
      {"tracking_recovery", "odometry_when_poor", &tr.odometry_when_poor, "a scan whose match stays above max_rmse and contradicts odometry is placed by odometry"},
      {"tracking_recovery", "odometry_gate", &tr.odometry_gate, "chi2 of that contradiction against odometry's covariance (3 dof)", 0, 1e9},
      {"tracking_recovery", "max_rmse", &tr.max_rmse, "m; a tracking match above this ICP RMSE (or a failed one) is searched again", 0, 10},
      {"tracking_recovery", "linear_window", &tr.linear_window, "m; half width of that search around odometry's guess", 0, 100},
      {"tracking_recovery", "angular_window", &tr.angular_window, "rad; half width of its heading window", 0, 3.2},
      {"tracking_recovery", "map_radius", &tr.map_radius, "m; local-map points within this of the newest keyframe are searched", 0.5, 1e3},
  };
  icp.insert(icp.end(), recovery.begin(), recovery.end());
  const std::vector<Entry> recovery_grid = GridEntries("tracking_recovery", tr.grid, "of that search");
  icp.insert(icp.end(), recovery_grid.begin(), recovery_grid.end());
  icp.push_back({"tracking_polish", "good_match_point_to_point_weight", &c.tracking_polish.good_match_point_to_point_weight, "point-to-point weight of a second polish of a tracking match whose RMSE is at most tracking_recovery.max_rmse (negative = off)", -1, 100});
  auto& df = c.dynamic_filter;
  icp.push_back(
      {"dynamic_filter", "enabled", &df.enabled,
       "leave out of tracking and loop closure the scan points that the local map's keyframes saw "
       "through (moved in since)"});
  icp.push_back({"dynamic_filter", "margin", &df.points.margin,
                 "m; both beams beside a point must end this much beyond it to see through it", 0,
                 100});
  icp.push_back(
      {"dynamic_filter", "min_through", &df.points.min_through,
       "keyframes that must see through a point (and more than hit it) for it to be left out", 1,
       1000});
  const std::vector<Entry> loop = IcpEntries("loop_icp", c.loop_icp);
  icp.insert(icp.end(), loop.begin(), loop.end());
  entries.insert(entries.begin() + pos, icp.begin(), icp.end());
  return entries;
}

std::string Format(const Value& v) {
  std::ostringstream os;
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          os << (*p ? "true" : "false");
        } else if constexpr (std::is_same_v<T, RobustKernel> || std::is_same_v<T, FactorMethod>) {
          os << ToString(*p);
        } else if constexpr (std::is_same_v<T, Solver>) {
          os << (*p == Solver::kGaussNewton ? "gn" : "lm");
        } else {
          os << *p;
        }
      },
      v);
  return os.str();
}

void Assign(const Entry& e, const YAML::Node& node, const std::string& path) {
  const std::size_t line = static_cast<std::size_t>(node.Mark().line + 1);
  const std::string name = e.section + "." + e.key;
  if (!node.IsScalar()) throw ParseError(path, line, name + ": expected a single value");
  const std::string text = node.Scalar();
  auto number = [&]() {
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw ParseError(path, line, name + ": '" + text + "' is not a number");
    }
    if (!std::isfinite(v) || v < e.min || v > e.max) {
      std::ostringstream msg;
      msg << name << ": " << text << " outside [" << e.min << ", " << e.max << "]";
      throw ParseError(path, line, msg.str());
    }
    return v;
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          try {
            *p = node.as<bool>();
          } catch (const YAML::Exception&) {
            throw ParseError(path, line, name + ": '" + text + "' is not true/false");
          }
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          try {
            *p = ParseRobustKernel(text);
          } catch (const Error& err) {
            throw ParseError(path, line, name + ": " + err.what());
          }
        } else if constexpr (std::is_same_v<T, Solver>) {
          if (text == "gn") {
            *p = Solver::kGaussNewton;
          } else if (text == "lm") {
            *p = Solver::kLevenbergMarquardt;
          } else {
            throw ParseError(path, line, name + ": '" + text + "' is not gn or lm");
          }
        } else if constexpr (std::is_same_v<T, FactorMethod>) {
          try {
            *p = ParseFactorMethod(text);
          } catch (const Error& err) {
            throw ParseError(path, line, name + ": " + err.what());
          }
        } else if constexpr (std::is_same_v<T, double>) {
          *p = number();
        } else {
          const double v = number();
          if (v != std::floor(v)) throw ParseError(path, line, name + ": '" + text + "' is not an integer");
          *p = static_cast<T>(v);
        }
      },
      e.value);
}

}  // namespace

PipelineConfig ReadPipelineConfig(const std::string& path) {
  PipelineConfig config = DefaultPipelineConfig();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ParseError(path, 0, "cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ParseError(path, static_cast<std::size_t>(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) return config;  // an empty file keeps every default
  if (!root.IsMap()) throw ParseError(path, 1, "config must be a map of sections");
  std::vector<Entry> entries = Entries(config);
  for (const auto& section : root) {
    const std::size_t sline = static_cast<std::size_t>(section.first.Mark().line + 1);
    if (!section.first.IsScalar()) throw ParseError(path, sline, "section name must be a plain word");
    const std::string s = section.first.Scalar();
    const bool known = std::any_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.section == s; });
    if (!known) throw ParseError(path, sline, "unknown section '" + s + "'");
    if (!section.second.IsMap()) throw ParseError(path, sline, "section '" + s + "' must be a map");
    for (const auto& kv : section.second) {
      if (!kv.first.IsScalar()) {
        throw ParseError(path, static_cast<std::size_t>(kv.first.Mark().line + 1), "key must be a plain word");
      }
      const std::string k = kv.first.Scalar();
      const auto it = std::find_if(entries.begin(), entries.end(),
                                   [&](const Entry& e) { return e.section == s && e.key == k; });
      if (it == entries.end()) {
        throw ParseError(path, static_cast<std::size_t>(kv.first.Mark().line + 1),
                         "unknown key '" + k + "' in section '" + s + "'");
      }
      Assign(*it, kv.second, path);
    }
  }
  return config;
}

void PrintPipelineConfig(std::ostream& os, const PipelineConfig& config) {
  PipelineConfig copy = config;
  os << "# slam2d run configuration: every parameter with its default.\n"
     << "# Pass a file with any subset of these to `slam2d run --config FILE.yaml`.\n";
  std::string section;
  for (const Entry& e : Entries(copy)) {
    if (e.section != section) {
      section = e.section;
      os << section << ":\n";
    }
    const std::string line = "  " + e.key + ": " + Format(e.value);
    os << line << std::string(line.size() < 44 ? 44 - line.size() : 1, ' ') << "# " << e.meaning << "\n";
  }
}

}  // namespace slam2d::tools
