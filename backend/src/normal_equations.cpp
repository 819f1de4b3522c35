// SPDX-License-Identifier: MIT
#include "slam2d/backend/normal_equations.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "slam2d/backend/se2_error.h"

namespace slam2d {

namespace {
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

NormalEquations::NormalEquations(const PoseGraph& graph, const std::vector<bool>& fixed) {
  const std::size_t n_nodes = graph.numNodes();
  offset_.assign(n_nodes, -1);
  int nb = 0;
  for (std::size_t i = 0; i < n_nodes; ++i) {
    if (i < fixed.size() && fixed[i]) continue;
    offset_[i] = 3 * nb++;
  }
  dimension_ = 3 * nb;

  // Block pattern of the upper triangle: (row block, column block) with row <= column.
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(graph.numEdges() + nb);
  for (int k = 0; k < nb; ++k) pairs.emplace_back(k, k);
  edges_.resize(graph.numEdges());
  for (std::size_t e = 0; e < graph.numEdges(); ++e) {
    const Edge& edge = graph.edges()[e];
    EdgeSlots& s = edges_[e];
    s.i = static_cast<int>(graph.IndexOf(edge.from));
    s.j = static_cast<int>(graph.IndexOf(edge.to));
    const int bi = offset_[s.i], bj = offset_[s.j];
    if (bi >= 0 && bj >= 0 && bi != bj) pairs.emplace_back(std::min(bi, bj) / 3, std::max(bi, bj) / 3);
  }
  // Sorted by column, then row, so each column's rows come out in order.
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  col_ptr_.assign(dimension_ + 1, 0);
  slot_start_.resize(pairs.size());
  diagonal_.resize(dimension_);
  row_idx_.clear();
  row_idx_.reserve(9 * pairs.size());  // 9 per off-diagonal block, 6 per diagonal one
  std::size_t p = 0;
  for (int c = 0; c < nb; ++c) {
    const std::size_t first = p;
    while (p < pairs.size() && pairs[p].second == c) ++p;
    for (int k = 0; k < 3; ++k) {
      const int col = 3 * c + k;
      col_ptr_[col] = static_cast<int>(row_idx_.size());
      for (std::size_t q = first; q < p; ++q) {
        const int r = pairs[q].first;
        slot_start_[q][k] = static_cast<int>(row_idx_.size());
        const int rows = r == c ? k + 1 : 3;  // the diagonal block: upper triangle only
        for (int d = 0; d < rows; ++d) row_idx_.push_back(3 * r + d);
      }
      diagonal_[col] = static_cast<int>(row_idx_.size()) - 1;
    }
  }
  col_ptr_[dimension_] = static_cast<int>(row_idx_.size());

  // Block column c's slots are pairs[column_start[c] .. column_start[c + 1]), sorted by row:
  // a short search within the column finds a slot.
  std::vector<int> column_start(nb + 1, 0);
  for (const auto& [r, c] : pairs) ++column_start[c + 1];
  for (int c = 0; c < nb; ++c) column_start[c + 1] += column_start[c];
  auto slot_of = [&](int r, int c) {
    const auto first = pairs.begin() + column_start[c], last = pairs.begin() + column_start[c + 1];
    const auto it = std::lower_bound(first, last, r, [](const auto& a, int row) { return a.first < row; });
    return static_cast<int>(it - pairs.begin());
  };
  for (EdgeSlots& s : edges_) {
    const int bi = offset_[s.i], bj = offset_[s.j];
    if (bi >= 0) s.ii = slot_of(bi / 3, bi / 3);
    if (bj >= 0) s.jj = slot_of(bj / 3, bj / 3);
    if (bi >= 0 && bj >= 0 && bi != bj) {
      s.ij_transposed = bj < bi;
      s.ij = slot_of(std::min(bi, bj) / 3, std::max(bi, bj) / 3);
    }
  }
  blocks_.resize(edges_.size());
  values_.assign(row_idx_.size(), 0.0);
  b_ = Eigen::VectorXd::Zero(dimension_);
}

void NormalEquations::AddBlock(int slot, const Eigen::Matrix3d& m, bool diagonal) {
  const std::array<int, 3>& start = slot_start_[slot];
  for (int k = 0; k < 3; ++k) {
    double* col = values_.data() + start[k];
    const int rows = diagonal ? k + 1 : 3;
    for (int d = 0; d < rows; ++d) col[d] += m(d, k);
  }
}

NormalEquations::FillStats NormalEquations::Fill(const PoseGraph& graph,
                                                 const KernelSet& kernels) {
  FillStats stats;
  const auto t0 = Clock::now();
  const auto& nodes = graph.nodes();
  const auto& edges = graph.edges();
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const EdgeSlots& s = edges_[e];
    const Edge& edge = edges[e];
    const EdgeLinearization lin =
        LinearizeEdge(nodes[s.i].pose, nodes[s.j].pose, edge.measurement);
    const Eigen::Vector3d oe = edge.information * lin.error;
    const double chi2 = lin.error.dot(oe);
    const KernelValue kv = EvaluateKernel(kernels[static_cast<int>(edge.kind)], chi2);
    stats.chi2 += chi2;
    stats.robust_cost += kv.cost;
    const Eigen::Matrix3d wo = kv.weight * edge.information;
    EdgeBlocks& blk = blocks_[e];
    const Eigen::Matrix3d atw = lin.A.transpose() * wo;
    const Eigen::Matrix3d btw = lin.B.transpose() * wo;
    blk.hii.noalias() = atw * lin.A;
    blk.hjj.noalias() = btw * lin.B;
    blk.hij.noalias() = atw * lin.B;
    blk.bi.noalias() = kv.weight * (lin.A.transpose() * oe);
    blk.bj.noalias() = kv.weight * (lin.B.transpose() * oe);
  }
  const auto t1 = Clock::now();
  std::fill(values_.begin(), values_.end(), 0.0);
  b_.setZero();
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const EdgeSlots& s = edges_[e];
    const EdgeBlocks& blk = blocks_[e];
    if (s.ii >= 0) {
      AddBlock(s.ii, blk.hii, true);
      b_.segment<3>(offset_[s.i]) += blk.bi;
    }
    if (s.jj >= 0) {
      AddBlock(s.jj, blk.hjj, true);
      b_.segment<3>(offset_[s.j]) += blk.bj;
    }
    if (s.ij >= 0) {
      if (s.ij_transposed) {
        AddBlock(s.ij, blk.hij.transpose(), false);
      } else {
        AddBlock(s.ij, blk.hij, false);
      }
    }
  }
  const auto t2 = Clock::now();
  stats.linearize_s = Seconds(t0, t1);
  stats.assemble_s = Seconds(t1, t2);
  return stats;
}

Eigen::MatrixXd NormalEquations::DenseH() const {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(dimension_, dimension_);
  for (int c = 0; c < dimension_; ++c) {
    for (int k = col_ptr_[c]; k < col_ptr_[c + 1]; ++k) {
      h(row_idx_[k], c) = values_[k];
      h(c, row_idx_[k]) = values_[k];
    }
  }
  return h;
}

double Chi2(const PoseGraph& graph) {
  double sum = 0.0;
  for (const Edge& e : graph.edges()) {
    const Eigen::Vector3d err =
        EdgeError(graph.node(e.from).pose, graph.node(e.to).pose, e.measurement);
    sum += err.dot(e.information * err);
  }
  return sum;
}

double RobustCost(const PoseGraph& graph, const KernelSet& kernels) {
  double sum = 0.0;
  for (const Edge& e : graph.edges()) {
    const Eigen::Vector3d err =
        EdgeError(graph.node(e.from).pose, graph.node(e.to).pose, e.measurement);
    sum += EvaluateKernel(kernels[static_cast<int>(e.kind)], err.dot(e.information * err)).cost;
  }
  return sum;
}

}  // namespace slam2d
