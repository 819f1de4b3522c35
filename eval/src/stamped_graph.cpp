// SPDX-License-Identifier: MIT
#include "slam2d/eval/stamped_graph.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {

PoseGraph ReadStampedGraph(const std::string& graph_path, const std::string& keyframes_path) {
  PoseGraph graph = ReadGraph(graph_path).graph;
  const Trajectory keyframes = ReadTum(keyframes_path);
  if (keyframes.size() != graph.numNodes()) {
    throw Error(keyframes_path + ": " + std::to_string(keyframes.size()) + " poses, but " +
                graph_path + " has " + std::to_string(graph.numNodes()) +
                " nodes (both must come from the same `slam2d run`)");
  }
  std::vector<Node*> nodes;
  for (Node& n : graph.nodes()) nodes.push_back(&n);
  std::sort(nodes.begin(), nodes.end(), [](const Node* a, const Node* b) { return a->id < b->id; });
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!keyframes[k].pose.isApprox(nodes[k]->pose, 1e-3)) {
      std::ostringstream msg;
      msg << keyframes_path << ": pose " << k + 1 << " " << keyframes[k].pose << " is not node "
          << nodes[k]->id << " of " << graph_path << " " << nodes[k]->pose
          << " (both must come from the same `slam2d run`)";
      throw Error(msg.str());
    }
    nodes[k]->timestamp = keyframes[k].timestamp;
  }
  return graph;
}

}  // namespace slam2d
