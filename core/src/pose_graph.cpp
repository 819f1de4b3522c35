// SPDX-License-Identifier: MIT
#include "slam2d/core/pose_graph.h"

#include <algorithm>
#include <numeric>
#include <ostream>
#include <sstream>

#include "slam2d/core/error.h"

namespace slam2d {

std::ostream& operator<<(std::ostream& os, NodeId id) { return os << id.value; }

std::string_view ToString(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kOdometry:
      return "odometry";
    case EdgeKind::kScanMatch:
      return "scan-match";
    case EdgeKind::kLoopClosure:
      return "loop-closure";
  }
  return "unknown";
}

std::size_t PoseGraph::AddNode(NodeId id, const Pose2& pose, double timestamp) {
  if (HasNode(id)) {
    std::ostringstream msg;
    msg << "duplicate node id " << id;
    throw Error(msg.str());
  }
  index_.emplace(id, nodes_.size());
  nodes_.push_back(Node{id, pose, timestamp});
  return nodes_.size() - 1;
}

std::size_t PoseGraph::IndexOf(NodeId id) const {
  // Most graphs number their nodes 0, 1, 2, ... in the order added: no lookup then.
  if (id.value >= 0 && static_cast<std::size_t>(id.value) < nodes_.size() &&
      nodes_[static_cast<std::size_t>(id.value)].id == id) {
    return static_cast<std::size_t>(id.value);
  }
  const auto it = index_.find(id);
  if (it == index_.end()) {
    std::ostringstream msg;
    msg << "no node with id " << id;
    throw Error(msg.str());
  }
  return it->second;
}

std::size_t PoseGraph::AddEdge(const Edge& edge) {
  IndexOf(edge.from);
  IndexOf(edge.to);
  edges_.push_back(edge);
  return edges_.size() - 1;
}

void PoseGraph::SetFixed(NodeId id, bool fixed) {
  IndexOf(id);
  const auto it = std::find(fixed_.begin(), fixed_.end(), id);
  if (fixed && it == fixed_.end()) fixed_.push_back(id);
  if (!fixed && it != fixed_.end()) fixed_.erase(it);
}

bool PoseGraph::IsFixed(NodeId id) const {
  return std::find(fixed_.begin(), fixed_.end(), id) != fixed_.end();
}

std::vector<std::vector<std::size_t>> PoseGraph::ConnectedComponents() const {
  // Union-find over node indices.
  std::vector<std::size_t> parent(nodes_.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Edge& e : edges_) {
    const std::size_t a = find(IndexOf(e.from)), b = find(IndexOf(e.to));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::unordered_map<std::size_t, std::size_t> slot;
  std::vector<std::vector<std::size_t>> components;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const std::size_t root = find(i);
    auto [it, inserted] = slot.emplace(root, components.size());
    if (inserted) components.emplace_back();
    components[it->second].push_back(i);
  }
  std::stable_sort(components.begin(), components.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return components;
}

}  // namespace slam2d
