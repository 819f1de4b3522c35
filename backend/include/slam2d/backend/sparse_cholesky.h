// SPDX-License-Identifier: MIT
// Sparse Cholesky factorisation of a symmetric positive-definite matrix: slam2d's 3x3-block
// one (pose graphs) or CHOLMOD's.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace slam2d {

/// Which factorisation to use. kBlock: slam2d's up-looking Cholesky on 3x3 blocks, or 2x2 and
/// 1x1 ones (LAGO's systems) (backend/src/block_cholesky.h), 3-4x faster than CHOLMOD's
/// simplicial LDL^T on pose graphs here (bench/RESULTS.md). kSupernodal: CHOLMOD's supernodal L L^T, whose dense supernodes go
/// to the BLAS; even on the nested dissection of 100,000-pose graphs, with OpenBLAS on two
/// threads, it is no faster than kBlock (bench/RESULTS.md, section 7). kAuto: kBlock for 3x3
/// blocks (pose graphs), else CHOLMOD simplicial.
enum class FactorMethod { kAuto, kSimplicial, kSupernodal, kBlock };
/// Every FactorMethod, in the order the choices are listed.
inline constexpr FactorMethod kFactorMethods[] = {FactorMethod::kAuto, FactorMethod::kBlock,
                                                  FactorMethod::kSimplicial,
                                                  FactorMethod::kSupernodal};

/// "auto", "block", "simplicial" or "supernodal".
const char* ToString(FactorMethod method);
/// The inverse of ToString; throws slam2d::Error naming the choices on anything else.
FactorMethod ParseFactorMethod(std::string_view text);

/// The fill-reducing ordering, computed on the graph of blocks. kAmd: SuiteSparse's
/// approximate minimum degree. kNestedDissection: METIS's (through CHOLMOD), with far less
/// fill on large graphs of many revisits. kAuto: AMD, and nested dissection as well once AMD's
/// factorisation would need kNestedDissectionMinFlops multiply-adds, whichever needs fewer
/// (below it the factorisation takes milliseconds, less than METIS would).
enum class FillOrdering { kAuto, kAmd, kNestedDissection };
/// Every FillOrdering, in the order the choices are listed.
inline constexpr FillOrdering kFillOrderings[] = {FillOrdering::kAuto, FillOrdering::kAmd,
                                                  FillOrdering::kNestedDissection};
inline constexpr double kNestedDissectionMinFlops = 2e8;

/// A fill-reducing ordering of the graph of blocks: permuted block k is block perm[k].
struct BlockOrdering {
  std::vector<int> perm;
  FillOrdering ordering = FillOrdering::kAmd;  ///< how it was found (kAmd or kNestedDissection)
};

/// "auto", "amd" or "metis".
const char* ToString(FillOrdering ordering);
/// The inverse of ToString; throws slam2d::Error naming the choices on anything else.
FillOrdering ParseFillOrdering(std::string_view text);

/// A sparse Cholesky factorisation of an n x n symmetric matrix given by its upper triangle in
/// compressed-column form. The fill-reducing ordering and symbolic analysis run once per
/// pattern (on the first Factorize after SetPattern) and are reused for every refactorisation
/// with new values. The ordering is computed on the graph of `block`-sized blocks (so each
/// node's unknowns stay together), expanded to the scalar unknowns, and applied to the pattern once
/// (the block factorisation, or CHOLMOD in its natural order, then factorises without copying
/// the matrix each time). CHOLMOD types stay in the .cpp.
class SparseCholesky {
 public:
  explicit SparseCholesky(FactorMethod method = FactorMethod::kAuto,
                          FillOrdering ordering = FillOrdering::kAuto);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Sets the pattern (row indices sorted within each column, upper triangle incl. the
  /// diagonal); drops any previous analysis and factor. `block` must divide n.
  void SetPattern(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                  int block = 1);
  /// The same with the block ordering given, not computed: one taken by an earlier
  /// SparseCholesky on a matrix of the same graph of blocks (its block size may differ).
  /// Throws slam2d::Error when `ordering.perm` is not a permutation of the n / block blocks.
  void SetPattern(int n, std::span<const int> col_ptr, std::span<const int> row_idx, int block,
                  const BlockOrdering& ordering);
  /// The value array matching the pattern; write new values here before Factorize().
  std::span<double> values();
  /// Numeric factorisation (analysis first when the pattern is new). Returns false when the
  /// matrix is not positive definite (the factor is then unusable).
  bool Factorize();
  /// Solves A x = rhs with the current factor (reuses its workspace).
  void Solve(std::span<const double> rhs, std::span<double> x);
  /// Solves A X = RHS for several right-hand sides.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& rhs);
  /// The 3x3 diagonal blocks of A^-1 (n a multiple of 3), in the caller's order: with the
  /// block factorisation by one selected inversion of the factor (1-2.5 factorisations'
  /// cost), with CHOLMOD simplicial by three solves per block; with CHOLMOD supernodal the
  /// matrix is factorised again by blocks for it.
  std::vector<Eigen::Matrix3d> InverseDiagonalBlocks();

  int dimension() const;
  /// Number of symbolic analyses (ordering + symbolic factorisation) run so far.
  int analyses() const;
  /// Number of nonzeros in the factor L (0 before the first analysis).
  long factor_nonzeros() const;
  /// Multiply-adds of one numeric factorisation, sum over the columns j of L of |L(:, j)|^2
  /// (Davis 2006, sec. 4.6), for GFlop/s figures; 0 before the first analysis.
  double factor_flops() const;
  bool supernodal() const;
  /// "block 3x3" (2x2, 1x1), "CHOLMOD simplicial" or "CHOLMOD supernodal".
  const char* method_name() const;
  /// The ordering taken (kAmd or kNestedDissection once a pattern is set).
  FillOrdering ordering() const;
  /// The block ordering taken, to reuse on another matrix of the same graph of blocks.
  const BlockOrdering& block_ordering() const;
  /// Seconds spent in the last analysis.
  double analysis_seconds() const;

 private:
  void SetPatternWith(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                      int block, const BlockOrdering* given);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam2d
