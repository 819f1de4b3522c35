// SPDX-License-Identifier: MIT
#include "slam2d/backend/lago.h"

#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <span>
#include <cmath>
#include <string>
#include <vector>

#include "slam2d/backend/sparse_cholesky.h"
#include "slam2d/core/error.h"
#include "spanning_forest.h"

namespace slam2d {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
using Triplets = std::vector<Eigen::Triplet<double>>;

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Factorises the symmetric positive-definite A given by upper-triangle triplets (duplicates
/// summed), `block` unknowns per node; with `ordering`, the block ordering of an earlier
/// system on the same graph of nodes (LAGO's three share it).
SparseCholesky FactorSpd(int n, int block, const Triplets& upper, const char* what,
                         const BlockOrdering* ordering = nullptr) {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> a(n, n);
  a.setFromTriplets(upper.begin(), upper.end());
  a.makeCompressed();
  const auto nnz = static_cast<std::size_t>(a.nonZeros());
  SparseCholesky chol(FactorMethod::kBlock);
  const std::span<const int> col_ptr(a.outerIndexPtr(), static_cast<std::size_t>(n) + 1);
  const std::span<const int> row_idx(a.innerIndexPtr(), nnz);
  if (ordering != nullptr) {
    chol.SetPattern(n, col_ptr, row_idx, block, *ordering);
  } else {
    chol.SetPattern(n, col_ptr, row_idx, block);
  }
  std::copy(a.valuePtr(), a.valuePtr() + nnz, chol.values().begin());
  if (!chol.Factorize()) {
    throw Error(std::string("LAGO: the ") + what + " system is singular");
  }
  return chol;
}

Eigen::VectorXd Solve(SparseCholesky& chol, const Eigen::VectorXd& rhs) {
  Eigen::VectorXd x(rhs.size());
  const auto n = static_cast<std::size_t>(rhs.size());
  chol.Solve({rhs.data(), n}, {x.data(), n});
  return x;
}

/// Adds w (x_j - x_i - c)^T (x_j - x_i - c) terms, B x B weight, to the normal equations over
/// the free unknowns (index u < 0: the end is held at `held`, which moves into c).
template <int B>
void AddDifference(int ui, int uj, const Eigen::Matrix<double, B, B>& w,
                   Eigen::Matrix<double, B, 1> c, const Eigen::Matrix<double, B, 1>& held_i,
                   const Eigen::Matrix<double, B, 1>& held_j, Triplets& upper,
                   Eigen::VectorXd& rhs) {
  if (ui < 0) c += held_i;
  if (uj < 0) c -= held_j;
  const Eigen::Matrix<double, B, 1> wc = w * c;
  auto diagonal = [&](int u) {
    for (int r = 0; r < B; ++r)
      for (int k = r; k < B; ++k) upper.emplace_back(B * u + r, B * u + k, w(r, k));
  };
  if (ui >= 0) {
    diagonal(ui);
    rhs.segment<B>(B * ui) -= wc;
  }
  if (uj >= 0) {
    diagonal(uj);
    rhs.segment<B>(B * uj) += wc;
  }
  if (ui >= 0 && uj >= 0) {
    const int p = std::min(ui, uj), q = std::max(ui, uj);
    for (int r = 0; r < B; ++r)
      for (int k = 0; k < B; ++k) upper.emplace_back(B * p + r, B * q + k, -w(r, k));
  }
}

struct Problem {
  std::vector<int> unknown;  // per node index: its unknown, or -1 for a root (held)
  int free_nodes = 0;
  std::vector<int> from, to;  // per edge: node indices of its ends
  std::vector<double> theta;  // per node index: heading (unwrapped); the roots' are held
};

/// The unknowns (every node but the forest's roots) and the edges' ends; the roots' headings.
Problem ForestProblem(const PoseGraph& graph) {
  const std::size_t n = graph.numNodes();
  const detail::SpanningForest forest = detail::BreadthFirstForest(graph);
  Problem p;
  p.unknown.assign(n, -1);
  p.theta.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (forest.parent_edge[i] >= 0) {
      p.unknown[i] = p.free_nodes++;
    } else {
      p.theta[i] = graph.nodes()[i].pose.theta();
    }
  }
  p.from.resize(graph.numEdges());
  p.to.resize(graph.numEdges());
  for (std::size_t e = 0; e < graph.numEdges(); ++e) {
    p.from[e] = static_cast<int>(graph.IndexOf(graph.edges()[e].from));
    p.to[e] = static_cast<int>(graph.IndexOf(graph.edges()[e].to));
  }
  return p;
}

/// Each edge's heading weight: the inverse of its heading variance, 1 / (Omega^-1)_33.
std::vector<double> HeadingWeights(const PoseGraph& graph) {
  std::vector<double> w(graph.numEdges());
  for (std::size_t e = 0; e < w.size(); ++e) {
    w[e] = 1.0 / graph.edges()[e].information.inverse()(2, 2);
  }
  return w;
}

/// Step 0: headings that need no wraps, from the chordal relaxation of the rotations (as
/// Carlone et al., "Initialization techniques for 3D SLAM", ICRA 2015, do in 3-D): each node's
/// rotation is relaxed to a free vector z_i = (cos th_i, sin th_i) and
///   min sum_ij w_ij |z_j - R(dtheta_ij) z_i|^2
/// is linear, with the roots' z held; th_i = atan2(z_i). Every loop's measurements weigh in,
/// so these headings do not carry a forest path's summed noise; overwrites p.theta of the free
/// nodes and returns the ordering of the graph of nodes that steps 1 and 2 reuse.
BlockOrdering ChordalHeadings(const PoseGraph& graph, Problem& p, const std::vector<double>& w) {
  const std::size_t m = graph.numEdges();
  Triplets upper;
  upper.reserve(10 * m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * p.free_nodes);
  const auto held = [&](int i) { return Eigen::Vector2d(std::cos(p.theta[i]), std::sin(p.theta[i])); };
  for (std::size_t e = 0; e < m; ++e) {
    const int i = p.from[e], j = p.to[e], ui = p.unknown[i], uj = p.unknown[j];
    // r = z_j - R z_i: d r / d z_j = I, d r / d z_i = -R.
    const Eigen::Matrix2d r = Pose2(0.0, 0.0, graph.edges()[e].measurement.theta()).rotation();
    Eigen::Vector2d c = Eigen::Vector2d::Zero();  // r = J_free z_free - c
    if (ui < 0) c += r * held(i);
    if (uj < 0) c -= held(j);
    const auto diagonal = [&](int u) {
      for (int k = 0; k < 2; ++k) upper.emplace_back(2 * u + k, 2 * u + k, w[e]);
    };
    if (uj >= 0) {
      diagonal(uj);
      rhs.segment<2>(2 * uj) += w[e] * c;
    }
    if (ui >= 0) {
      diagonal(ui);  // R^T R = I
      rhs.segment<2>(2 * ui) -= w[e] * r.transpose() * c;
    }
    if (ui >= 0 && uj >= 0) {
      // H(i, j) = (-R)^T I = -R^T; its transpose -R sits at (j, i).
      const Eigen::Matrix2d hij = -w[e] * r.transpose();
      const bool i_first = ui < uj;
      const int a = std::min(ui, uj), b = std::max(ui, uj);
      for (int rr = 0; rr < 2; ++rr)
        for (int k = 0; k < 2; ++k)
          upper.emplace_back(2 * a + rr, 2 * b + k, i_first ? hij(rr, k) : hij(k, rr));
    }
  }
  SparseCholesky chol = FactorSpd(2 * p.free_nodes, 2, upper, "chordal rotation");
  const Eigen::VectorXd z = Solve(chol, rhs);
  for (std::size_t i = 0; i < p.unknown.size(); ++i) {
    const int u = p.unknown[i];
    if (u >= 0) p.theta[i] = std::atan2(z[2 * u + 1], z[2 * u]);
  }
  return chol.block_ordering();
}

/// Step 1: the wrap-resolved heading least squares; overwrites p.theta of the free nodes.
/// The wraps come from step 0's headings first, then again from each solution's, until they
/// no longer change (at most kWrapRounds solves). The matrix does not depend on the wraps:
/// one factorisation, one solve per round.
int SolveHeadings(const PoseGraph& graph, Problem& p, const std::vector<double>& w,
                  const BlockOrdering& ordering, int& rounds) {
  constexpr int kWrapRounds = 10;
  const std::size_t m = graph.numEdges();
  using V1 = Eigen::Matrix<double, 1, 1>;
  Triplets upper;
  upper.reserve(3 * m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p.free_nodes);
  std::vector<double> k(m, std::nan(""));
  for (std::size_t e = 0; e < m; ++e) {
    AddDifference<1>(p.unknown[p.from[e]], p.unknown[p.to[e]], V1(w[e]), V1(0.0), V1(0.0), V1(0.0),
                     upper, rhs);
  }
  SparseCholesky chol = FactorSpd(p.free_nodes, 1, upper, "heading", &ordering);
  int wrapped = 0;
  for (rounds = 0; rounds < kWrapRounds; ++rounds) {
    bool changed = false;
    wrapped = 0;
    rhs.setZero();
    for (std::size_t e = 0; e < m; ++e) {
      const int i = p.from[e], j = p.to[e], ui = p.unknown[i], uj = p.unknown[j];
      const double dth = graph.edges()[e].measurement.theta();
      const double ke = std::round((p.theta[j] - p.theta[i] - dth) / kTwoPi);
      changed = changed || ke != k[e];
      k[e] = ke;
      wrapped += ke != 0.0;
      double c = dth + kTwoPi * ke;  // th_j - th_i should be c; held ends move into c
      if (ui < 0) c += p.theta[i];
      if (uj < 0) c -= p.theta[j];
      if (ui >= 0) rhs[ui] -= w[e] * c;
      if (uj >= 0) rhs[uj] += w[e] * c;
    }
    if (!changed) break;
    const Eigen::VectorXd th = Solve(chol, rhs);
    for (std::size_t i = 0; i < p.unknown.size(); ++i) {
      if (p.unknown[i] >= 0) p.theta[i] = th[p.unknown[i]];
    }
  }
  return wrapped;
}

/// Every edge's translation information a multiple of the identity (city10000, M3500, the
/// generated worlds): rotating it changes nothing, so x and y decouple.
bool IsotropicTranslations(const PoseGraph& graph) {
  for (const Edge& e : graph.edges()) {
    const Eigen::Matrix3d& m = e.information;
    if (m(0, 1) != 0.0 || m(0, 0) != m(1, 1)) return false;
  }
  return true;
}

/// Step 2: the position least squares at the headings p.theta; writes the free poses. With
/// isotropic translation information, one scalar Laplacian (the heading system's pattern)
/// serves x and y; otherwise one system of 2x2 blocks R_i Omega_tt R_i^T.
void SolvePositions(PoseGraph& graph, const Problem& p, const BlockOrdering& ordering) {
  const bool isotropic = IsotropicTranslations(graph);
  const int b = isotropic ? 1 : 2;
  Triplets upper;
  upper.reserve((isotropic ? 3 : 7) * graph.numEdges());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * p.free_nodes);  // isotropic: x, then y
  Eigen::VectorXd ry = Eigen::VectorXd::Zero(isotropic ? p.free_nodes : 0);
  for (std::size_t e = 0; e < graph.numEdges(); ++e) {
    const Edge& edge = graph.edges()[e];
    const int i = p.from[e], j = p.to[e];
    const Eigen::Matrix2d r = Pose2(0.0, 0.0, p.theta[i]).rotation();
    const Eigen::Vector2d m = r * edge.measurement.translation();
    const Eigen::Vector2d ti = graph.nodes()[i].pose.translation();
    const Eigen::Vector2d tj = graph.nodes()[j].pose.translation();
    if (!isotropic) {
      const Eigen::Matrix2d w = r * edge.information.topLeftCorner<2, 2>() * r.transpose();
      AddDifference<2>(p.unknown[i], p.unknown[j], w, m, ti, tj, upper, rhs);
      continue;
    }
    using V1 = Eigen::Matrix<double, 1, 1>;
    const double w = edge.information(0, 0);
    AddDifference<1>(p.unknown[i], p.unknown[j], V1(w), V1(m.x()), V1(ti.x()), V1(tj.x()), upper,
                     rhs);
    // y has x's matrix: only its right-hand side.
    const int ui = p.unknown[i], uj = p.unknown[j];
    double c = m.y();
    if (ui < 0) c += ti.y();
    if (uj < 0) c -= tj.y();
    if (ui >= 0) ry[ui] -= w * c;
    if (uj >= 0) ry[uj] += w * c;
  }
  const int n = b * p.free_nodes;
  SparseCholesky chol = FactorSpd(n, b, upper, "position", &ordering);
  Eigen::VectorXd xy(2 * p.free_nodes);
  if (isotropic) {
    const Eigen::VectorXd x = Solve(chol, rhs.head(n)), y = Solve(chol, ry);
    for (int u = 0; u < p.free_nodes; ++u) xy[2 * u] = x[u], xy[2 * u + 1] = y[u];
  } else {
    xy = Solve(chol, rhs);
  }
  for (std::size_t i = 0; i < p.unknown.size(); ++i) {
    const int u = p.unknown[i];
    if (u >= 0) graph.nodes()[i].pose = Pose2(xy[2 * u], xy[2 * u + 1], p.theta[i]);
  }
}

}  // namespace

LagoSummary InitializeLago(PoseGraph& graph) {
  LagoSummary sum;
  if (graph.numNodes() == 0) return sum;
  Problem p = ForestProblem(graph);
  if (p.free_nodes == 0) return sum;
  auto t = std::chrono::steady_clock::now();
  const std::vector<double> w = HeadingWeights(graph);
  const BlockOrdering ordering = ChordalHeadings(graph, p, w);
  sum.wrapped_edges = SolveHeadings(graph, p, w, ordering, sum.wrap_rounds);
  sum.heading_s = Since(t);
  t = std::chrono::steady_clock::now();
  SolvePositions(graph, p, ordering);
  sum.position_s = Since(t);
  return sum;
}

}  // namespace slam2d
