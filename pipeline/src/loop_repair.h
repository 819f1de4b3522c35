// SPDX-License-Identifier: MIT
// Loops the online pass missed, found again from the map's check of itself: a region whose
// walls one traversal hits where another saw through is two passes of one place drawn apart.
// Each keyframe of the hitting traversal is searched against the nearest keyframe of the
// seeing one over a wide window; what is found is kept only if, optimised in, the map no longer
// contradicts itself as much.
#pragma once

#include <cstddef>
#include <vector>

#include "keyframe_graph.h"
#include "refiner.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/pipeline/map_consistency.h"

namespace slam2d::pipeline {

/// What the repair found and whether the map check accepted it.
struct LoopRepair {
  std::vector<RefinedClosure> closures;   ///< accepted: to be added to the graph
  std::size_t searched = 0;               ///< keyframe pairs searched
  std::size_t rejected_as_outliers = 0;   ///< matched, then disagreeing with the others
  std::size_t rejected_by_map_check = 0;  ///< left, but the map check turned them down
};

/// The map check of `graph`'s keyframes at `poses` (index = keyframe).
MapConsistency CheckKeyframes(const KeyframeGraph& graph, const std::vector<Pose2>& poses,
                              const MapConsistencyOptions& options);

/// Closures that join the traversals of each region of `found` (the check of `graph`'s current
/// estimate): the later traversal's keyframes (every repair_stride-th) against the other
/// traversal's keyframe nearest each, by a correlative search over repair_window and
/// repair_angular_window, then ICP with loop closure's checks (inliers, RMSE, no ambiguity, no
/// degeneracy, free space). Added to a copy of the graph and optimised (as online, then with
/// `final_options`), a closure that then disagrees with the estimate by more than
/// context_agreement (context_agreement_theta) is left out. A region's closures are kept when
/// at least repair_min_closures remain and, optimised in, the map check's contradicted
/// endpoints fall by at least half and the region count falls.
LoopRepair RepairMissedLoops(const KeyframeGraph& graph, const MapConsistency& found,
                             const PipelineConfig& config, const OptimizerOptions& final_options);

}  // namespace slam2d::pipeline
