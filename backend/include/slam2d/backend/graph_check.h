// SPDX-License-Identifier: MIT
// Checks a pose graph built in code before optimisation, and chooses the gauge.
#pragma once

#include <vector>

#include "slam2d/core/pose_graph.h"

namespace slam2d {

/// Throws slam2d::Error naming the offending node or edge when: a pose is not finite, an edge
/// ends at a missing node or at its own start, a measurement is not finite, an information
/// matrix is not finite, not symmetric, or not positive definite.
void ValidateGraph(const PoseGraph& graph);

/// The nodes held constant, as a mask over node indices. The gauge: every FIXed node; when
/// there is none, the first node. Disconnected graphs: every weakly connected component must
/// contain a fixed node. A component without one is an error naming the component (its size
/// and first node id) unless `anchor_components`, which fixes each such component's first
/// node (the components are then optimised independently, each in its own frame).
std::vector<bool> ChooseFixedNodes(const PoseGraph& graph, bool anchor_components);

}  // namespace slam2d
