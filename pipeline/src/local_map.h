// SPDX-License-Identifier: MIT
// The local map each scan is tracked against: the merged points of the last keyframes.
#pragma once

#include <optional>
#include <vector>

#include "keyframe_graph.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d::pipeline {

/// The points of the last LocalMapOptions::keyframes keyframes in the world frame (moved
/// points included: what is still there a moment later), with what tracking's matches share:
/// the KD-tree, its normals, the likelihood grid of a re-search, the keyframes' beam views.
/// Rebuilt whenever a keyframe is added or the graph is re-optimised.
class LocalMap {
 public:
  explicit LocalMap(const PipelineConfig& config);

  void Rebuild(const KeyframeGraph& graph);

  const KdTree2& tree() const { return *tree_; }
  /// Computed lazily per target point, so shared by the matches between rebuilds.
  TargetNormals& normals() { return *normals_; }
  /// The likelihood field of the map near the newest keyframe (TrackingRecoveryOptions::
  /// map_radius; a scan is within a keyframe step of it), built the first time it is asked for.
  const LikelihoodGrid& Grid();
  /// The local map's keyframes' beam views, placed where the graph had them at the rebuild.
  const std::vector<PlacedView>& views() const { return views_; }

 private:
  LocalMapOptions options_;
  std::size_t normal_neighbors_;
  double normal_radius_;
  double grid_radius_;
  LikelihoodGridOptions grid_options_;
  Eigen::Vector2d newest_position_ = Eigen::Vector2d::Zero();
  std::optional<KdTree2> tree_;  ///< world frame
  std::optional<TargetNormals> normals_;
  std::optional<LikelihoodGrid> grid_;
  std::vector<PlacedView> views_;
};

}  // namespace slam2d::pipeline
