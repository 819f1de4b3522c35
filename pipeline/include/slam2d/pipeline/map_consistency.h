// SPDX-License-Identifier: MIT
// The map checks itself: where the keyframes' scans hit what other keyframes, far apart in
// time, saw straight through. A wall drawn twice, side by side (a missed or a wrong loop
// closure), is crossed by the beams of the pass that placed it right.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/frontend/free_space.h"

namespace slam2d {

/// What counts as a contradiction, and which contradictions make a region.
struct MapConsistencyOptions {
  bool enabled = true;
  double min_time_gap = 30.0;     ///< s; views of a keyframe are at least this far from it in time
  double view_radius = 4.0;       ///< m; views lie within this of the keyframe
  int max_views = 4;              ///< views per keyframe: the nearest of each other traversal
  int traversal_gap = 7;          ///< keyframes; a larger index step starts another traversal
  int beam_stride = 2;            ///< every this-many-th beam of a keyframe is tested
  double max_point_range = 15.0;  ///< m; farther endpoints are not tested
  double margin = 0.3;            ///< m; as DynamicPointOptions::margin
  int own_offset = 2;             ///< keyframes; keyframe i +- this must also hit the point
  double region_cell = 0.5;       ///< m; cells of the grid regions are connected on
  int min_cell_beams = 3;         ///< contradicted endpoints a cell needs to join a region...
  double min_cell_linearity = 2.5;  ///< ...spread this many times more along than across
  double max_bend = 0.5;        ///< rad; neighbouring cells join when their directions differ less
  int min_beams = 40;           ///< contradicted endpoints of a region
  int min_keyframes = 10;       ///< keyframes that hit it, and keyframes that saw through it
  double min_length = 3.0;      ///< m, along the region's main axis
  double min_elongation = 3.0;  ///< length over width (4 standard deviations across)
};

/// A keyframe as the check sees it: where the graph put it and what its scan saw.
struct ConsistencyKeyframe {
  double timestamp = 0.0;  ///< s
  Pose2 T_world_robot;
  const RangeView* view = nullptr;  ///< not owned
};

/// A group of contradicted endpoints that passed every test of MapConsistencyOptions.
struct InconsistentRegion {
  Eigen::Vector2d centre{0.0, 0.0};              ///< m, world frame: the mean of its endpoints
  Eigen::Vector2d min{0.0, 0.0}, max{0.0, 0.0};  ///< m, bounding box of its endpoints
  double length = 0.0;                           ///< m, extent along the main axis
  double width = 0.0;                            ///< m, 4 standard deviations across it
  std::size_t beams = 0;                         ///< contradicted endpoints
  std::vector<std::size_t> keyframes;  ///< indices of the keyframes whose beams hit it, sorted
  std::vector<std::size_t> viewers;    ///< indices of the keyframes that saw through it, sorted
  std::size_t traversals = 0;          ///< distinct traversals among keyframes and viewers
};

/// A contradicted endpoint (world frame) and the region it went to (-1: none).
struct ContradictedPoint {
  Eigen::Vector2d p{0.0, 0.0};
  int region = -1;
};

struct MapConsistency {
  /// 1 - (endpoints in regions) / (endpoints a view saw): 1 for a map that agrees with itself.
  double score = 1.0;
  std::size_t tested = 0;        ///< endpoints at least one view saw (hit or saw through)
  std::size_t contradicted = 0;  ///< of those, seen through and hit by their own traversal
  std::vector<InconsistentRegion> regions;  ///< largest first
  std::vector<ContradictedPoint> points;    ///< every contradicted endpoint, for drawing
};

/// Tests the endpoints of each keyframe's scan (every beam_stride-th real return within
/// max_point_range) against the views of up to max_views keyframes at least min_time_gap away
/// in time, within view_radius, the nearest of each traversal (a run of keyframes no more than
/// traversal_gap indices apart). An endpoint is contradicted when more of its views see
/// through it (Classify with `margin`) than hit it, and keyframe i - own_offset or
/// i + own_offset hits it too: a static structure of its own traversal, not a person walking.
/// Contradicted endpoints are binned in cells of region_cell; a cell with min_cell_beams that
/// run along a line (min_cell_linearity) joins its 8-neighbours that run the same way (within
/// max_bend) into a region, one straight stretch of structure; a region counts with min_beams
/// endpoints, min_keyframes keyframes hitting it and min_keyframes seeing through it, and its
/// endpoints spread min_length along their main axis and min_elongation times more than across: a
/// wall, not a person, a door or a pane of glass. Only reads; deterministic.
MapConsistency CheckMapConsistency(std::span<const ConsistencyKeyframe> keyframes,
                                   const MapConsistencyOptions& options);

}  // namespace slam2d
