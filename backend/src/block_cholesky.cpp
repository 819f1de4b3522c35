// SPDX-License-Identifier: MIT
#include "block_cholesky.h"

#include <cmath>

#include "slam2d/core/error.h"

namespace slam2d::detail {

namespace {

// Lower-triangular L with D = L L^T for a symmetric 3x3 D given by its upper triangle;
// false when D is not positive definite.
bool Cholesky3(const Eigen::Matrix3d& d, Eigen::Matrix3d& l) {
  l.setZero();
  const double a00 = d(0, 0);
  if (!(a00 > 0.0)) return false;
  l(0, 0) = std::sqrt(a00);
  l(1, 0) = d(0, 1) / l(0, 0);
  l(2, 0) = d(0, 2) / l(0, 0);
  const double a11 = d(1, 1) - l(1, 0) * l(1, 0);
  if (!(a11 > 0.0)) return false;
  l(1, 1) = std::sqrt(a11);
  l(2, 1) = (d(1, 2) - l(2, 0) * l(1, 0)) / l(1, 1);
  const double a22 = d(2, 2) - l(2, 0) * l(2, 0) - l(2, 1) * l(2, 1);
  if (!(a22 > 0.0) || !std::isfinite(a22)) return false;
  l(2, 2) = std::sqrt(a22);
  return true;
}

// (L^-1)^T of a lower-triangular 3x3 L with a positive diagonal.
Eigen::Matrix3d InverseTranspose3(const Eigen::Matrix3d& l) {
  Eigen::Matrix3d inv = Eigen::Matrix3d::Zero();
  inv(0, 0) = 1.0 / l(0, 0);
  inv(1, 1) = 1.0 / l(1, 1);
  inv(2, 2) = 1.0 / l(2, 2);
  inv(1, 0) = -l(1, 0) * inv(0, 0) * inv(1, 1);
  inv(2, 1) = -l(2, 1) * inv(1, 1) * inv(2, 2);
  inv(2, 0) = -(l(2, 0) * inv(0, 0) + l(2, 1) * inv(1, 0)) * inv(2, 2);
  return inv.transpose();
}

// The same for any B x B block, column by column (B = 1, 2: LAGO's systems).
template <int B>
bool Cholesky(const Eigen::Matrix<double, B, B>& d, Eigen::Matrix<double, B, B>& l) {
  if constexpr (B == 3) {
    return Cholesky3(d, l);
  } else {
    l.setZero();
    for (int j = 0; j < B; ++j) {
      double s = d(j, j);
      for (int k = 0; k < j; ++k) s -= l(j, k) * l(j, k);
      if (!(s > 0.0) || !std::isfinite(s)) return false;
      l(j, j) = std::sqrt(s);
      for (int i = j + 1; i < B; ++i) {
        double t = d(j, i);  // the upper triangle
        for (int k = 0; k < j; ++k) t -= l(i, k) * l(j, k);
        l(i, j) = t / l(j, j);
      }
    }
    return true;
  }
}

template <int B>
Eigen::Matrix<double, B, B> InverseTranspose(const Eigen::Matrix<double, B, B>& l) {
  if constexpr (B == 3) {
    return InverseTranspose3(l);
  } else {
    using M = Eigen::Matrix<double, B, B>;
    M inv = l.template triangularView<Eigen::Lower>().solve(M::Identity());
    return inv.transpose();
  }
}

}  // namespace

template <int B>
void BlockCholesky<B>::Analyze(int nb, std::span<const int> col_ptr, std::span<const int> row_idx) {
  if (nb < 0 || col_ptr.size() != static_cast<std::size_t>(nb) + 1) {
    throw Error("BlockCholesky::Analyze: inconsistent pattern");
  }
  nb_ = nb;
  const auto unb = static_cast<std::size_t>(nb);
  a_ptr_.assign(col_ptr.begin(), col_ptr.end());
  a_row_.assign(row_idx.begin(), row_idx.begin() + col_ptr[static_cast<std::size_t>(nb)]);
  // Elimination tree of the symmetric matrix from its upper triangle (cs_etree).
  std::vector<int> parent(unb, -1), ancestor(unb, -1);
  for (int k = 0; k < nb; ++k) {
    for (int p = a_ptr_[k]; p < a_ptr_[k + 1]; ++p) {
      for (int i = a_row_[p]; i != -1 && i < k;) {
        const int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1) parent[i] = k;
        i = next;
      }
    }
  }
  // Pattern of each row of L: the nodes reached from A(0:k-1, k) up the tree (cs_ereach),
  // pushed so that every node comes after its descendants.
  std::vector<int>& mark = scratch_[0];
  std::vector<int>& stack = scratch_[1];
  std::vector<int>& path = scratch_[2];
  std::vector<int>& count = scratch_[3];
  mark.assign(unb, -1);
  stack.assign(unb, 0);
  path.assign(unb, 0);
  count.assign(unb, 1);
  std::vector<int> rows;  // row patterns, concatenated
  row_ptr_.assign(unb + 1, 0);
  for (int k = 0; k < nb; ++k) {
    mark[k] = k;
    int top = nb;
    for (int p = a_ptr_[k]; p < a_ptr_[k + 1]; ++p) {
      int len = 0;
      for (int i = a_row_[p]; i < k && mark[i] != k; i = parent[i]) {
        path[len++] = i;
        mark[i] = k;
      }
      while (len > 0) stack[--top] = path[--len];
    }
    for (int t = top; t < nb; ++t) {
      rows.push_back(stack[t]);
      ++count[stack[t]];
    }
    row_ptr_[k + 1] = static_cast<int>(rows.size());
  }
  l_ptr_.assign(unb + 1, 0);
  for (int j = 0; j < nb; ++j) l_ptr_[j + 1] = l_ptr_[j] + count[j];
  // Columns of L fill in increasing row order: the diagonal, then row k's entries as k grows.
  std::vector<int> next(unb);
  for (int j = 0; j < nb; ++j) next[j] = l_ptr_[j];
  l_row_.assign(static_cast<std::size_t>(l_ptr_[nb]), 0);
  row_pattern_.resize(rows.size());
  for (int j = 0; j < nb; ++j) l_row_[next[j]++] = j;
  for (int k = 0; k < nb; ++k) {
    for (int t = row_ptr_[k]; t < row_ptr_[k + 1]; ++t) {
      const int i = rows[t];
      const int pos = next[i]++;
      l_row_[pos] = k;
      row_pattern_[t] = {i, pos};
    }
  }
  l_.assign(static_cast<std::size_t>(l_ptr_[nb]), Block::Zero());
  diag_inv_t_.assign(unb, Block::Zero());
  work_.assign(unb, Block::Zero());
}

template <int B>
bool BlockCholesky<B>::Factorize(std::span<const double> blocks) {
  constexpr std::size_t kSize = B * B;
  if (blocks.size() != kSize * a_row_.size()) {
    throw Error("BlockCholesky::Factorize: size mismatch");
  }
  for (int k = 0; k < nb_; ++k) {
    // Scatter column k of the upper triangle as row k of the lower one: work(i) = A(k, i).
    Block d = Block::Zero();
    for (int p = a_ptr_[k]; p < a_ptr_[k + 1]; ++p) {
      const Eigen::Map<const Block> a(blocks.data() + kSize * static_cast<std::size_t>(p));
      if (a_row_[p] == k) {
        d = a;
      } else {
        work_[a_row_[p]] = a.transpose();
      }
    }
    // Solve L(0:k-1, 0:k-1) L(k, 0:k-1)^T = A(0:k-1, k), one block column at a time.
    for (int t = row_ptr_[k]; t < row_ptr_[k + 1]; ++t) {
      const auto [i, pos] = row_pattern_[t];
      const Block lki = work_[i] * diag_inv_t_[i];
      work_[i].setZero();
      for (int p = l_ptr_[i] + 1; p < pos; ++p) work_[l_row_[p]].noalias() -= lki * l_[p].transpose();
      d.noalias() -= lki * lki.transpose();
      l_[pos] = lki;
    }
    Block lkk;
    // The loop left work_ all zero (every row it touched is in row k's pattern, after i).
    if (!Cholesky<B>(d, lkk)) return false;
    l_[l_ptr_[k]] = lkk;
    diag_inv_t_[k] = InverseTranspose<B>(lkk);
  }
  return true;
}

template <int B>
void BlockCholesky<B>::Solve(std::span<double> x) const {
  if (x.size() != B * static_cast<std::size_t>(nb_)) throw Error("BlockCholesky::Solve: size");
  using Vector = Eigen::Matrix<double, B, 1>;
  using Vec = Eigen::Map<Vector>;
  for (int j = 0; j < nb_; ++j) {  // L z = b
    Vec xj(x.data() + B * j);
    xj = diag_inv_t_[j].transpose() * Vector(xj);
    for (int p = l_ptr_[j] + 1; p < l_ptr_[j + 1]; ++p) {
      Vec(x.data() + B * l_row_[p]).noalias() -= l_[p] * xj;
    }
  }
  for (int j = nb_ - 1; j >= 0; --j) {  // L^T x = z
    Vec xj(x.data() + B * j);
    Vector s = xj;
    for (int p = l_ptr_[j] + 1; p < l_ptr_[j + 1]; ++p) {
      s.noalias() -= l_[p].transpose() * Vec(x.data() + B * l_row_[p]);
    }
    xj = diag_inv_t_[j] * s;
  }
}

template <int B>
std::vector<typename BlockCholesky<B>::Block> BlockCholesky<B>::InverseDiagonalBlocks() const {
  // Z = A^-1 on L's pattern, stored like L. With A = L L^T, Z L = L^-T (upper triangular),
  // so for i > j: Z_ij = -(sum_{k > j} Z_ik L_kj) L_jj^-1, and
  // Z_jj = (L_jj^-T - sum_{k > j} Z_jk L_kj) L_jj^-1, the sums over k in column j of L.
  std::vector<Block> z(l_.size(), Block::Zero());
  std::vector<Block> acc(static_cast<std::size_t>(nb_), Block::Zero());
  std::vector<int> in_column(static_cast<std::size_t>(nb_), -1);  // row -> its position in column j
  for (int j = nb_ - 1; j >= 0; --j) {
    const int first = l_ptr_[j] + 1, last = l_ptr_[j + 1];
    for (int p = first; p < last; ++p) in_column[l_row_[p]] = p;
    // acc[i] = sum_k Z_ik L_kj for i, k in column j: Z_ik is stored in column min(i, k).
    for (int q = first; q < last; ++q) {
      const int k = l_row_[q];
      const Block& lkj = l_[q];
      acc[k].noalias() += z[l_ptr_[k]] * lkj;  // Z_kk
      for (int p = l_ptr_[k] + 1; p < l_ptr_[k + 1]; ++p) {
        const int r = l_row_[p];
        const int in_j = in_column[r];
        if (in_j < 0) continue;
        acc[r].noalias() += z[p] * lkj;                   // Z_rk L_kj (r > k)
        acc[k].noalias() += z[p].transpose() * l_[in_j];  // Z_kr L_rj = Z_rk^T L_rj
      }
    }
    const Block l_inv = diag_inv_t_[j].transpose();  // L_jj^-1
    Block zjj = diag_inv_t_[j];                       // L_jj^-T
    for (int q = first; q < last; ++q) {
      const int i = l_row_[q];
      z[q].noalias() = -acc[i] * l_inv;               // Z_ij
      zjj.noalias() -= z[q].transpose() * l_[q];      // Z_ji L_ij
      acc[i].setZero();
      in_column[i] = -1;
    }
    const Block d = zjj * l_inv;
    z[l_ptr_[j]] = 0.5 * (d + d.transpose());
  }
  std::vector<Block> out(static_cast<std::size_t>(nb_));
  for (int j = 0; j < nb_; ++j) out[j] = z[l_ptr_[j]];
  return out;
}

template <int B>
long BlockCholesky<B>::nonzeros() const {
  return B * (B + 1) / 2L * nb_ + static_cast<long>(B) * B * (static_cast<long>(l_row_.size()) - nb_);
}

template <int B>
std::vector<int> BlockCholesky<B>::column_block_counts() const {
  std::vector<int> counts(static_cast<std::size_t>(nb_));
  for (int j = 0; j < nb_; ++j) counts[static_cast<std::size_t>(j)] = l_ptr_[j + 1] - l_ptr_[j];
  return counts;
}

template class BlockCholesky<1>;
template class BlockCholesky<2>;
template class BlockCholesky<3>;

}  // namespace slam2d::detail
