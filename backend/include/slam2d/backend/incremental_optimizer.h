// SPDX-License-Identifier: MIT
// A pose graph that grows and is re-optimised, keeping the symbolic analysis between runs.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "slam2d/backend/optimizer.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d {

namespace detail {
class OptimizerCore;
}


/// Owns a PoseGraph for a front end that adds nodes and edges as it goes. Optimize() starts
/// from the current estimate. The sparsity pattern, fill-reducing ordering and symbolic
/// factorisation are kept while only values change (poses, repeated optimisation, other
/// options) and rebuilt on the next Optimize() after nodes, edges or fixed nodes changed.
class IncrementalOptimizer {
 public:
  explicit IncrementalOptimizer(OptimizerOptions options = {});
  /// Starts from an existing graph (validated on the first Optimize()).
  explicit IncrementalOptimizer(PoseGraph graph, OptimizerOptions options = {});
  ~IncrementalOptimizer();
  IncrementalOptimizer(IncrementalOptimizer&&) noexcept;
  IncrementalOptimizer& operator=(IncrementalOptimizer&&) noexcept;

  void AddNode(NodeId id, const Pose2& pose,
               double timestamp = std::numeric_limits<double>::quiet_NaN());
  /// Throws slam2d::Error when an end is missing.
  void AddEdge(const Edge& edge);
  void SetFixed(NodeId id, bool fixed = true);
  /// Changes a node's current estimate (keeps the analysis).
  void SetPose(NodeId id, const Pose2& pose);

  /// Optimises with the options given at construction / the ones passed.
  OptimizationSummary Optimize();
  OptimizationSummary Optimize(const OptimizerOptions& options);

  Pose2 pose(NodeId id) const { return graph_.node(id).pose; }
  const PoseGraph& graph() const { return graph_; }
  const OptimizerOptions& options() const { return options_; }
  void set_options(const OptimizerOptions& options);

  /// Marginal covariance of a node's [x, y, theta] at the current estimate: the node's 3x3
  /// block of H^-1, from three solves with the sparse factor (no dense inverse). Units m^2,
  /// m rad, rad^2. Zero for a fixed node. Uses the kernels of the current options.
  Eigen::Matrix3d MarginalCovariance(NodeId id);
  /// Every node's marginal covariance, and every node's cross-covariance with node `id`, at
  /// the current estimate, from one factorisation: the diagonal blocks of H^-1 by a selected
  /// inversion of the sparse factor (1-2.5 factorisations' cost; three solves per node
  /// with a CHOLMOD factor), the cross-covariances by three solves. With them the covariance
  /// of any node relative to `id` follows without another factorisation.
  MarginalCovariances Covariances(NodeId id);

  /// How many symbolic analyses (ordering + symbolic factorisation) have run so far.
  int symbolic_analyses() const { return analyses_; }

 private:
  void EnsureCore();

  PoseGraph graph_;
  OptimizerOptions options_;
  std::unique_ptr<detail::OptimizerCore> core_;
  bool structure_changed_ = true;
  int analyses_ = 0;
};

}  // namespace slam2d
