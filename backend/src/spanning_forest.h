// SPDX-License-Identifier: MIT
// Private: the breadth-first spanning forest behind the spanning-tree and LAGO initial guesses.
#pragma once

#include <cstddef>
#include <vector>

#include "slam2d/core/pose_graph.h"

namespace slam2d::detail {

/// Node indices in breadth-first order, each tree's root first; parent_edge[i] is the edge
/// that reached node index i, or -1 for a root. Roots: the fixed nodes (or, when none, the
/// first node), then the first node of every component they do not reach. Each node's
/// odometry edges are expanded before its other edges.
struct SpanningForest {
  std::vector<std::size_t> order;
  std::vector<long> parent_edge;
};
SpanningForest BreadthFirstForest(const PoseGraph& graph);

/// The other end (node index) of edge `e` seen from node index `i`.
inline std::size_t OtherEnd(const PoseGraph& graph, std::size_t e, std::size_t i) {
  const Edge& edge = graph.edges()[e];
  const std::size_t a = graph.IndexOf(edge.from);
  return a == i ? graph.IndexOf(edge.to) : a;
}

}  // namespace slam2d::detail
