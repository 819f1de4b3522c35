// SPDX-License-Identifier: MIT
// Initial guess by chaining edge measurements along a spanning tree.
#pragma once

#include "slam2d/core/pose_graph.h"

namespace slam2d {

/// Overwrites the poses of all non-root nodes by chaining measurements breadth-first from the
/// roots: X_j = X_i Z_ij along an edge i -> j, X_i = X_j Z_ij^-1 against it. Roots keep their
/// poses: the fixed nodes (or, when none, the first node); a component no root reaches is
/// chained from its first node. Each node's odometry edges are expanded before its other
/// edges, so ties in hop count are broken in favour of odometry. O(nodes + edges).
void InitializeSpanningTree(PoseGraph& graph);

}  // namespace slam2d
