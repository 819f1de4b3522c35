// SPDX-License-Identifier: MIT
#include "slam2d/backend/spanning_tree.h"

#include <cstddef>
#include <deque>
#include <vector>

#include "spanning_forest.h"

namespace slam2d {

namespace detail {

SpanningForest BreadthFirstForest(const PoseGraph& graph) {
  const std::size_t n = graph.numNodes();
  SpanningForest f;
  f.parent_edge.assign(n, -1);
  if (n == 0) return f;
  // Incident edges per node, odometry first (stable within each class).
  std::vector<std::vector<std::size_t>> incident(n);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t e = 0; e < graph.numEdges(); ++e) {
      const Edge& edge = graph.edges()[e];
      if ((edge.kind == EdgeKind::kOdometry) != (pass == 0)) continue;
      incident[graph.IndexOf(edge.from)].push_back(e);
      incident[graph.IndexOf(edge.to)].push_back(e);
    }
  }
  std::vector<bool> seen(n, false);
  std::deque<std::size_t> queue;
  auto bfs = [&]() {
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      f.order.push_back(i);
      for (std::size_t e : incident[i]) {
        const std::size_t other = OtherEnd(graph, e, i);
        if (seen[other]) continue;
        seen[other] = true;
        f.parent_edge[other] = static_cast<long>(e);
        queue.push_back(other);
      }
    }
  };
  for (NodeId id : graph.fixed()) {
    const std::size_t i = graph.IndexOf(id);
    if (!seen[i]) {
      seen[i] = true;
      queue.push_back(i);
    }
  }
  if (queue.empty()) {
    seen[0] = true;
    queue.push_back(0);
  }
  bfs();
  for (std::size_t i = 0; i < n; ++i) {
    if (seen[i]) continue;
    seen[i] = true;
    queue.push_back(i);
    bfs();
  }
  return f;
}

}  // namespace detail

void InitializeSpanningTree(PoseGraph& graph) {
  const detail::SpanningForest f = detail::BreadthFirstForest(graph);
  for (std::size_t i : f.order) {
    if (f.parent_edge[i] < 0) continue;
    const auto e = static_cast<std::size_t>(f.parent_edge[i]);
    const Edge& edge = graph.edges()[e];
    const std::size_t parent = detail::OtherEnd(graph, e, i);
    const Pose2 xp = graph.nodes()[parent].pose;
    graph.nodes()[i].pose = graph.IndexOf(edge.from) == parent ? xp * edge.measurement
                                                               : xp * edge.measurement.inverse();
  }
}

}  // namespace slam2d
