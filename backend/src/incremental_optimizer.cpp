// SPDX-License-Identifier: MIT
#include "slam2d/backend/incremental_optimizer.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "optimizer_core.h"
#include "slam2d/backend/graph_check.h"
#include "slam2d/core/error.h"

namespace slam2d {

IncrementalOptimizer::IncrementalOptimizer(OptimizerOptions options)
    : options_(std::move(options)) {}
IncrementalOptimizer::IncrementalOptimizer(PoseGraph graph, OptimizerOptions options)
    : graph_(std::move(graph)), options_(std::move(options)) {}
IncrementalOptimizer::~IncrementalOptimizer() = default;
IncrementalOptimizer::IncrementalOptimizer(IncrementalOptimizer&&) noexcept = default;
IncrementalOptimizer& IncrementalOptimizer::operator=(IncrementalOptimizer&&) noexcept = default;

void IncrementalOptimizer::AddNode(NodeId id, const Pose2& pose, double timestamp) {
  graph_.AddNode(id, pose, timestamp);
  structure_changed_ = true;
}

void IncrementalOptimizer::AddEdge(const Edge& edge) {
  graph_.AddEdge(edge);
  structure_changed_ = true;
}

void IncrementalOptimizer::SetFixed(NodeId id, bool fixed) {
  if (graph_.IsFixed(id) == fixed) return;
  graph_.SetFixed(id, fixed);
  structure_changed_ = true;
}

void IncrementalOptimizer::SetPose(NodeId id, const Pose2& pose) {
  if (!std::isfinite(pose.x()) || !std::isfinite(pose.y()) || !std::isfinite(pose.theta())) {
    throw Error("SetPose: pose is not finite");
  }
  graph_.node(id).pose = pose;
  if (core_) core_->PosesChanged();
}

void IncrementalOptimizer::set_options(const OptimizerOptions& options) {
  if (options.factor_method != options_.factor_method || options.ordering != options_.ordering ||
      options.anchor_components != options_.anchor_components) {
    structure_changed_ = true;
  }
  options_ = options;
  if (core_) core_->PosesChanged();  // kernels may differ: the cached factor is stale
}

void IncrementalOptimizer::EnsureCore() {
  if (!structure_changed_ && core_) return;
  ValidateGraph(graph_);
  core_ = std::make_unique<detail::OptimizerCore>(graph_, options_);
  structure_changed_ = false;
}

OptimizationSummary IncrementalOptimizer::Optimize() { return Optimize(options_); }

OptimizationSummary IncrementalOptimizer::Optimize(const OptimizerOptions& options) {
  if (options.factor_method != options_.factor_method || options.ordering != options_.ordering ||
      options.anchor_components != options_.anchor_components) {
    options_ = options;
    structure_changed_ = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  EnsureCore();
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int before = core_->analyses();
  OptimizationSummary s = core_->Run(graph_, options);
  s.setup_s = setup_s;
  s.total_s += setup_s;
  analyses_ += core_->analyses() - before;
  return s;
}

Eigen::Matrix3d IncrementalOptimizer::MarginalCovariance(NodeId id) {
  const std::size_t i = graph_.IndexOf(id);
  EnsureCore();
  const int before = core_->analyses();
  const Eigen::Matrix3d m = core_->Marginal(graph_, options_.kernels, i);
  analyses_ += core_->analyses() - before;
  return m;
}

MarginalCovariances IncrementalOptimizer::Covariances(NodeId id) {
  const std::size_t i = graph_.IndexOf(id);
  EnsureCore();
  const int before = core_->analyses();
  MarginalCovariances c = core_->Covariances(graph_, options_.kernels, i);
  analyses_ += core_->analyses() - before;
  return c;
}

}  // namespace slam2d
