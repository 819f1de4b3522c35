// SPDX-License-Identifier: MIT
// Private: sparse Cholesky L L^T on B x B blocks: 3 for pose graphs (three unknowns per node),
// 2 and 1 for LAGO's systems.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace slam2d::detail {

/// Up-looking sparse Cholesky (Davis 2006, "Direct Methods for Sparse Linear Systems",
/// cs_chol, sec. 4.7) in which every entry is a dense B x B block: each of the scalar
/// algorithm's multiply-adds becomes a fixed-size B x B product, so the index bookkeeping is
/// paid once per block instead of once per number. The matrix must already be ordered (the
/// caller applies the fill-reducing permutation); the elimination tree, the pattern of
/// every row of L and where each entry of L goes are computed once by Analyze and reused
/// by every Factorize.
template <int B>
class BlockCholesky {
 public:
  using Block = Eigen::Matrix<double, B, B>;

  /// Block pattern of the upper triangle of the matrix: `nb` block columns, block rows sorted
  /// within each column, the diagonal block present in every column.
  void Analyze(int nb, std::span<const int> col_ptr, std::span<const int> row_idx);
  /// Numeric factorisation. `blocks` holds B^2 doubles per block of the pattern, in the pattern's
  /// order, each block column-major; of a diagonal block only the upper triangle is read.
  /// Returns false when the matrix is not positive definite (or not finite).
  bool Factorize(std::span<const double> blocks);
  /// Solves L L^T x = b in place (x holds b on entry), B nb values.
  void Solve(std::span<double> x) const;
  /// The diagonal blocks of A^-1 from the current factor, by the selected inversion of
  /// Takahashi, Fagan and Chin (1973): the entries of A^-1 on the pattern of L, from the last
  /// column back, each from entries already computed (the pattern is closed under the
  /// recurrence), without forming the dense inverse. Costs 1-2.5 factorisations (M3500 2.0 ms,
  /// city10000 26 ms: bench/RESULTS.md).
  std::vector<Block> InverseDiagonalBlocks() const;

  int block_columns() const { return nb_; }
  /// Scalar nonzeros of L: B (B + 1) / 2 per diagonal block, B^2 per off-diagonal block.
  long nonzeros() const;
  /// Blocks in each block column of L, the diagonal block included.
  std::vector<int> column_block_counts() const;

 private:
  int nb_ = 0;
  std::vector<int> a_ptr_, a_row_;   // the matrix's block pattern (upper)
  std::vector<int> l_ptr_, l_row_;   // L's block pattern by columns, diagonal first
  // Row k of L, in the topological order the up-looking solve needs: (column i, position of
  // L(k, i) in l_) for row_pattern_[row_ptr_[k] .. row_ptr_[k + 1]).
  std::vector<int> row_ptr_;
  std::vector<std::pair<int, int>> row_pattern_;
  std::vector<Block> l_;             // blocks of L, by columns
  std::vector<Block> diag_inv_t_;    // L(k, k)^-T
  std::vector<Block> work_;          // the row being computed, scattered by column
  std::array<std::vector<int>, 4> scratch_;  // Analyze's work arrays
};

using BlockCholesky3 = BlockCholesky<3>;

}  // namespace slam2d::detail
