// SPDX-License-Identifier: MIT
#include "eval_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"
#include "slam2d/eval/alignment.h"

namespace slam2d::tools {
namespace {

const Rgb kGroundTruth{240, 130, 20};  // orange, wider than the estimate: seen beneath it
const Rgb kEstimate{30, 100, 230};
const Rgb kError{210, 50, 40};

std::string Metres(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

FigureSeries Line(const Trajectory& t, std::string label, Rgb color, double width) {
  FigureSeries s;
  s.label = std::move(label);
  s.color = color;
  s.line_width_px = width;
  s.points.reserve(t.size());
  for (const StampedPose& p : t) s.points.push_back(p.pose.translation());
  return s;
}

}  // namespace

Figure TrajectoryFigure(const EvalPlotInput& in) {
  Figure f;
  f.title = in.aligned ? "Trajectory and ground truth (SE(2)-aligned)"
                       : "Trajectory and ground truth (not aligned)";
  f.x_label = "x [m]";
  f.y_label = "y [m]";
  f.equal_aspect = true;
  const Trajectory gt = TransformTrajectory(in.ate->T_gt_est.inverse(), *in.ground_truth);
  f.series.push_back(Line(gt, "ground truth", kGroundTruth, 3.5));
  f.series.push_back(Line(*in.estimate,
                          "estimate (ATE RMSE " + Metres(in.ate->translation.rmse) + ")", kEstimate,
                          1.5));
  if (in.map != nullptr) {
    const MapImage& m = *in.map;
    f.raster = FigureRaster{.image = DrawMap(m),
                            .x0 = m.origin.x(),
                            .y0 = m.origin.y(),
                            .width = m.width * m.resolution,
                            .height = m.height * m.resolution,
                            .label = "map"};
  }
  return f;
}

Figure ErrorFigure(const EvalPlotInput& in) {
  const AteResult& ate = *in.ate;
  Figure f;
  f.title = "Translational error over time (ATE per pose)";
  f.x_label = "time since the first pose [s]";
  f.y_label = "translational error [m]";
  f.y_from_zero = true;
  FigureSeries e;
  e.label = "error";
  e.color = kError;
  const double t0 =
      ate.pairs.empty() ? 0.0 : (*in.ground_truth)[ate.pairs.front().ground_truth].timestamp;
  for (std::size_t i = 0; i < ate.pairs.size(); ++i) {
    const double t = (*in.ground_truth)[ate.pairs[i].ground_truth].timestamp - t0;
    e.points.emplace_back(t, ate.translation_m[i]);
  }
  f.series.push_back(e);
  if (e.points.size() >= 2) {
    FigureSeries rmse;
    rmse.label = "RMSE " + Metres(ate.translation.rmse);
    rmse.color = {120, 120, 120};
    rmse.line_width_px = 1.0;
    rmse.points = {{e.points.front().x(), ate.translation.rmse},
                   {e.points.back().x(), ate.translation.rmse}};
    f.series.push_back(rmse);
  }
  return f;
}

Figure RelationsFigure(const RelationsMetric& m) {
  std::vector<double> errors;
  for (const RelationError& e : m.errors) errors.push_back(e.translation_m);
  const int bins = std::clamp(static_cast<int>(std::lround(std::sqrt(errors.size()))), 5, 40);
  const Histogram h = ComputeHistogram(errors, bins);
  Figure f;
  f.title = "Relations: translational error of each relation";
  f.x_label = "translational error [m]";
  f.y_label = "relations";
  f.y_from_zero = true;
  FigureSeries s;
  s.kind = FigureSeries::Kind::kBars;
  s.bar_width = h.bin_width;
  s.color = kEstimate;
  s.label = std::to_string(errors.size()) + " relations, mean " + Metres(m.translation_abs_m.mean);
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    s.points.emplace_back(h.lo + (i + 0.5) * h.bin_width, static_cast<double>(h.counts[i]));
  }
  f.series.push_back(s);
  return f;
}

std::optional<MapImage> PlotMap(const std::string& map, const std::string& estimate) {
  namespace fs = std::filesystem;
  if (!map.empty()) return ReadMapYaml(map);
  const fs::path yaml = fs::path(estimate) / "map.yaml";
  if (fs::is_directory(estimate) && fs::exists(yaml)) return ReadMapYaml(yaml.string());
  return std::nullopt;
}

std::string PlotPrefix(const std::string& plot) {
  for (const char* ext : {".png", ".svg"}) {
    if (plot.size() > 4 && plot.ends_with(ext)) return plot.substr(0, plot.size() - 4);
  }
  return plot;
}

std::vector<std::string> WriteEvalPlots(const std::string& prefix, const EvalPlotInput& in) {
  std::vector<std::pair<std::string, Figure>> figures;
  if (in.ate != nullptr) {
    if (in.ate->pairs.empty()) throw Error("--plot: no associated poses to draw");
    figures.emplace_back("trajectory", TrajectoryFigure(in));
    figures.emplace_back("error", ErrorFigure(in));
  }
  if (in.relations != nullptr) {
    if (in.relations->errors.empty()) throw Error("--plot: no scored relations to draw");
    figures.emplace_back("relations", RelationsFigure(*in.relations));
  }
  for (const auto& [name, figure] : figures) LayoutFigure(figure);  // throws before any file
  std::vector<std::string> written;
  for (const auto& [name, figure] : figures) {
    const std::string base = prefix + "_" + name;
    WriteFigurePng(base + ".png", figure);
    WriteFigureSvg(base + ".svg", figure);
    written.push_back(base + ".png");
    written.push_back(base + ".svg");
  }
  return written;
}

}  // namespace slam2d::tools
