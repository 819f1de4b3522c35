// SPDX-License-Identifier: MIT
#include "slam2d/backend/spanning_tree.h"

#include <cstddef>
#include <deque>
#include <vector>

namespace slam2d {

void InitializeSpanningTree(PoseGraph& graph) {
  const std::size_t n = graph.numNodes();
  if (n == 0) return;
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
      const Pose2 xi = graph.nodes()[i].pose;
      for (std::size_t e : incident[i]) {
        const Edge& edge = graph.edges()[e];
        const std::size_t a = graph.IndexOf(edge.from), b = graph.IndexOf(edge.to);
        const std::size_t other = a == i ? b : a;
        if (seen[other]) continue;
        seen[other] = true;
        graph.nodes()[other].pose =
            a == i ? xi * edge.measurement : xi * edge.measurement.inverse();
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
}

}  // namespace slam2d
