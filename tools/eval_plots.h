// SPDX-License-Identifier: MIT
// `slam2d eval --plot PREFIX`: the figures of an evaluation, each as PREFIX_<name>.png and .svg.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "slam2d/core/map_image.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/figure.h"
#include "slam2d/eval/metrics.h"
#include "slam2d/eval/trajectory_errors.h"

namespace slam2d::tools {

/// What an evaluation can draw; null members are left out.
struct EvalPlotInput {
  const Trajectory* estimate = nullptr;
  const Trajectory* ground_truth = nullptr;  ///< with `ate`
  const AteResult* ate = nullptr;
  const RelationsMetric* relations = nullptr;
  const MapImage* map = nullptr;  ///< the estimate's map, drawn beneath the trajectories
  bool aligned = true;            ///< the ATE's alignment was estimated (not --no-align)
};

/// The estimate and the ground truth in the estimate's (and its map's) frame: the ground truth
/// moved by the inverse of the ATE alignment. One line series per trajectory, all poses.
Figure TrajectoryFigure(const EvalPlotInput& in);
/// The ATE translational error of each associated pose over seconds since the first one.
Figure ErrorFigure(const EvalPlotInput& in);
/// A histogram of the relations' translational errors.
Figure RelationsFigure(const RelationsMetric& m);

/// The map drawn beneath the trajectories: `map` (map_server YAML) when given, else the map.yaml
/// of `estimate` when it is a `slam2d run` output directory, else none.
std::optional<MapImage> PlotMap(const std::string& map, const std::string& estimate);

/// "out.png" or "out.svg" -> "out"; anything else unchanged.
std::string PlotPrefix(const std::string& plot);

/// Builds every figure the input allows (trajectory and error with an ATE, relations with
/// relations), checks all, then writes PREFIX_trajectory, PREFIX_error and PREFIX_relations
/// (.png and .svg). Returns the files written.
std::vector<std::string> WriteEvalPlots(const std::string& prefix, const EvalPlotInput& in);

}  // namespace slam2d::tools
