// SPDX-License-Identifier: MIT
// Dense refinement after the online pass: with loops closed the estimate is good enough for
// ICP from it alone, so every keyframe is matched against the earlier traversals that now lie
// within refine_radius, including those whose closure was missed online because the drift
// was too large at the time.
#pragma once

#include <vector>

#include "keyframe_graph.h"

namespace slam2d::pipeline {

/// A closure the refinement found, not yet in the graph.
struct RefinedClosure {
  Edge edge;
  LoopClosure closure;
  bool degenerate = false;  ///< kept without its unobserved axis
};

/// What the refinement found.
struct Refinement {
  std::vector<RefinedClosure> closures;
  std::size_t rejected_free_space = 0;  ///< passed ICP's checks, failed the free-space check
};

/// ICP-only closures between keyframes within refine_radius of each other in `graph`'s
/// estimate, every refine_stride-th keyframe, the nearest of each earlier traversal not
/// already linked, accepted when ICP's checks pass, its correction is below the bounds and
/// free space does not contradict it (FreeSpaceConflict).
Refinement RefineClosures(const KeyframeGraph& graph,
                          const LoopClosureOptions& options, const IcpOptions& icp,
                          const MatchNoiseFloor& noise, double voxel_size);

}  // namespace slam2d::pipeline
