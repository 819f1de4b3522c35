// SPDX-License-Identifier: MIT
// The sparse normal equations H dx = -b of a pose graph, assembled in 3x3 blocks.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "slam2d/backend/robust_kernel.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d {

/// One robust kernel per EdgeKind, indexed by static_cast<int>(kind).
using KernelSet = std::array<RobustKernel, 3>;

/// Gauss-Newton normal equations of F(x) = sum_ij rho(e_ij^T Omega_ij e_ij) (Grisetti et al.
/// 2010, eqs. 34-36, with IRLS weights w_ij = rho'(s_ij)):
///   H = sum J_ij^T w Omega J_ij,  b = sum J_ij^T w Omega e_ij,  J_ij = [.. A_ij .. B_ij ..].
/// Unknowns: [x, y, theta] of every free node in node order (fixed nodes hold the gauge and
/// have no unknowns). The upper triangle of H is kept in compressed-column form whose pattern
/// is built once by the constructor; Fill() refills values in place without allocating.
/// The graph's nodes and edges must not be added or removed between construction and Fill().
class NormalEquations {
 public:
  /// `fixed[i]` is true for node index i held constant. Throws slam2d::Error on an edge to a
  /// missing node.
  NormalEquations(const PoseGraph& graph, const std::vector<bool>& fixed);

  struct FillStats {
    double chi2 = 0.0;         ///< sum e^T Omega e (g2o's chi2)
    double robust_cost = 0.0;  ///< sum rho(e^T Omega e)
    double linearize_s = 0.0;  ///< errors, Jacobians and per-edge blocks
    double assemble_s = 0.0;   ///< scattering the blocks into H and b
  };
  /// Linearises every edge at the graph's current poses and refills H and b.
  FillStats Fill(const PoseGraph& graph, const KernelSet& kernels);

  int dimension() const { return dimension_; }
  /// Offset of node index i's unknowns in dx, or -1 when it is fixed.
  int OffsetOf(std::size_t node_index) const { return offset_[node_index]; }
  const std::vector<int>& col_ptr() const { return col_ptr_; }
  const std::vector<int>& row_idx() const { return row_idx_; }
  const std::vector<double>& values() const { return values_; }
  /// Position of each diagonal entry H(k, k) in values().
  const std::vector<int>& diagonal() const { return diagonal_; }
  const Eigen::VectorXd& b() const { return b_; }
  /// The full symmetric H as a dense matrix (for tests and small problems).
  Eigen::MatrixXd DenseH() const;

 private:
  struct EdgeSlots {
    int i = -1, j = -1;  // node indices
    int ii = -1, jj = -1, ij = -1;  // block slots (-1: fixed end)
    bool ij_transposed = false;  // true when node j's block column precedes node i's
  };
  struct EdgeBlocks {
    Eigen::Matrix3d hii, hij, hjj;
    Eigen::Vector3d bi, bj;
  };
  void AddBlock(int slot, const Eigen::Matrix3d& m, bool diagonal);

  int dimension_ = 0;
  std::vector<int> offset_;
  std::vector<int> col_ptr_, row_idx_, diagonal_;
  std::vector<std::array<int, 3>> slot_start_;  // per block slot: start of each of 3 columns
  std::vector<EdgeSlots> edges_;
  std::vector<EdgeBlocks> blocks_;
  std::vector<double> values_;
  Eigen::VectorXd b_;
};

/// g2o's chi2 of the graph at its current poses: sum e^T Omega e.
double Chi2(const PoseGraph& graph);
/// sum rho(e^T Omega e) with the kernel of each edge's kind.
double RobustCost(const PoseGraph& graph, const KernelSet& kernels);

}  // namespace slam2d
