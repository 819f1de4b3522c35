// SPDX-License-Identifier: MIT
// Marginal covariances from the optimiser's factorisation of H at the current poses.
#include "optimizer_core.h"
#include "slam2d/core/error.h"

namespace slam2d::detail {

Eigen::MatrixXd OptimizerCore::InverseColumns(int o) {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(eq_.dimension(), 3);
  rhs(o, 0) = rhs(o + 1, 1) = rhs(o + 2, 2) = 1.0;
  return chol_.Solve(rhs);
}

void OptimizerCore::EnsureExactFactor(const PoseGraph& graph, const KernelSet& kernels) {
  if (exact_factor_) return;
  eq_.Fill(graph, kernels);
  UpdateDamping(false);
  if (!FactorWithLambda(0.0)) {
    throw Error("marginal covariance: H is not positive definite at the current estimate");
  }
  exact_factor_ = true;
}

Eigen::Matrix3d OptimizerCore::Marginal(const PoseGraph& graph, const KernelSet& kernels,
                                        std::size_t i) {
  const int o = eq_.OffsetOf(i);
  if (o < 0) return Eigen::Matrix3d::Zero();
  EnsureExactFactor(graph, kernels);
  const Eigen::Matrix3d block = InverseColumns(o).block<3, 3>(o, 0);
  return 0.5 * (block + block.transpose());
}

MarginalCovariances OptimizerCore::Covariances(const PoseGraph& graph, const KernelSet& kernels,
                                               std::size_t i) {
  MarginalCovariances out;
  out.diagonal.assign(graph.numNodes(), Eigen::Matrix3d::Zero());
  out.with_node.assign(graph.numNodes(), Eigen::Matrix3d::Zero());
  if (eq_.dimension() == 0) return out;
  EnsureExactFactor(graph, kernels);
  const std::vector<Eigen::Matrix3d> blocks = chol_.InverseDiagonalBlocks();
  const int o = eq_.OffsetOf(i);
  const Eigen::MatrixXd cols = o >= 0 ? InverseColumns(o) : Eigen::MatrixXd();
  for (std::size_t k = 0; k < graph.numNodes(); ++k) {
    const int ok = eq_.OffsetOf(k);
    if (ok < 0) continue;
    out.diagonal[k] = blocks[static_cast<std::size_t>(ok / 3)];
    if (o >= 0) out.with_node[k] = cols.block<3, 3>(ok, 0);
  }
  if (o >= 0) out.with_node[i] = 0.5 * (out.with_node[i] + out.with_node[i].transpose());
  return out;
}

}  // namespace slam2d::detail
