// SPDX-License-Identifier: MIT
#include "slam2d/backend/graph_check.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "slam2d/core/error.h"

namespace slam2d {

namespace {

bool Finite(const Pose2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.theta());
}

[[noreturn]] void EdgeError(std::size_t index, const Edge& e, const std::string& what) {
  std::ostringstream os;
  os << "edge " << index << " (" << e.from << " -> " << e.to << "): " << what;
  throw Error(os.str());
}

}  // namespace

void ValidateGraph(const PoseGraph& graph) {
  for (const Node& n : graph.nodes()) {
    if (!Finite(n.pose)) {
      std::ostringstream os;
      os << "node " << n.id << ": pose is not finite";
      throw Error(os.str());
    }
  }
  for (std::size_t k = 0; k < graph.numEdges(); ++k) {
    const Edge& e = graph.edges()[k];
    if (!graph.HasNode(e.from)) EdgeError(k, e, "start node is missing");
    if (!graph.HasNode(e.to)) EdgeError(k, e, "end node is missing");
    if (e.from == e.to) EdgeError(k, e, "edge connects a node to itself");
    if (!Finite(e.measurement)) EdgeError(k, e, "measurement is not finite");
    const Eigen::Matrix3d& info = e.information;
    if (!info.allFinite()) EdgeError(k, e, "information matrix is not finite");
    const double scale = info.cwiseAbs().maxCoeff();
    if ((info - info.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      EdgeError(k, e, "information matrix is not symmetric");
    }
    Eigen::LLT<Eigen::Matrix3d> llt(info);
    if (scale <= 0.0 || llt.info() != Eigen::Success) {
      EdgeError(k, e, "information matrix is not positive definite");
    }
  }
}

std::vector<bool> ChooseFixedNodes(const PoseGraph& graph, bool anchor_components) {
  std::vector<bool> fixed(graph.numNodes(), false);
  for (NodeId id : graph.fixed()) fixed[graph.IndexOf(id)] = true;
  if (graph.numNodes() == 0) return fixed;
  if (graph.fixed().empty()) fixed[0] = true;
  for (const auto& component : graph.ConnectedComponents()) {
    bool anchored = false;
    for (std::size_t i : component) anchored = anchored || fixed[i];
    if (anchored) continue;
    std::size_t first = component.front();
    for (std::size_t i : component) first = std::min(first, i);
    if (anchor_components) {
      fixed[first] = true;
      continue;
    }
    std::ostringstream os;
    os << "the pose graph is disconnected: a component of " << component.size()
       << " node(s) containing node " << graph.nodes()[first].id
       << " has no fixed node and no edge to the rest (fix one of its nodes, connect it, or"
       << " anchor each component)";
    throw Error(os.str());
  }
  return fixed;
}

}  // namespace slam2d
