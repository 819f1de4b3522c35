// SPDX-License-Identifier: MIT
// The pose graph: nodes are poses, edges are relative-pose measurements.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "slam2d/core/node_id.h"
#include "slam2d/core/pose2.h"

namespace slam2d {

enum class EdgeKind { kOdometry, kScanMatch, kLoopClosure };
std::string_view ToString(EdgeKind kind);

struct Node {
  NodeId id;
  Pose2 pose;                                            ///< T_world_node (estimate)
  double timestamp = std::numeric_limits<double>::quiet_NaN();  ///< s, NaN when unknown
};

/// Measurement of node `to` in the frame of node `from`: Z = X_from^-1 X_to, with information
/// matrix (inverse covariance) in [x, y, theta] order (g2o's convention).
struct Edge {
  NodeId from;
  NodeId to;
  Pose2 measurement;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  EdgeKind kind = EdgeKind::kOdometry;
};

/// Nodes in insertion order (index = position), edges in insertion order, a set of fixed nodes.
class PoseGraph {
 public:
  /// Adds a node; throws slam2d::Error on a duplicate id. Returns its index.
  std::size_t AddNode(NodeId id, const Pose2& pose,
                      double timestamp = std::numeric_limits<double>::quiet_NaN());
  /// Adds an edge; throws slam2d::Error when either end is missing. Returns its index.
  std::size_t AddEdge(const Edge& edge);
  /// Marks a node fixed (held constant by the optimiser); throws when it is missing.
  void SetFixed(NodeId id, bool fixed = true);

  bool HasNode(NodeId id) const { return index_.count(id) != 0; }
  /// Index of a node; throws slam2d::Error when missing.
  std::size_t IndexOf(NodeId id) const;
  const Node& node(NodeId id) const { return nodes_[IndexOf(id)]; }
  Node& node(NodeId id) { return nodes_[IndexOf(id)]; }
  bool IsFixed(NodeId id) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  std::vector<Node>& nodes() { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  std::vector<Edge>& edges() { return edges_; }
  /// Fixed node ids, in the order they were fixed.
  const std::vector<NodeId>& fixed() const { return fixed_; }

  std::size_t numNodes() const { return nodes_.size(); }
  std::size_t numEdges() const { return edges_.size(); }

  /// Weakly connected components, each a list of node indices; the largest first.
  std::vector<std::vector<std::size_t>> ConnectedComponents() const;

 private:
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<NodeId> fixed_;
  std::unordered_map<NodeId, std::size_t> index_;
};

}  // namespace slam2d
