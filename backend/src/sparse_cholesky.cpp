// SPDX-License-Identifier: MIT
// The only file that includes cholmod.h.
#include "slam2d/backend/sparse_cholesky.h"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "block_cholesky.h"
#include "fill_ordering.h"
#include "permuted_pattern.h"
#include "slam2d/core/error.h"

namespace slam2d {

// slam2d's block factorisation of the permuted matrix (1x1, 2x2 or 3x3 blocks): the block
// pattern, where each of the caller's values goes, and the factor.
struct BlockFactor {
  std::variant<detail::BlockCholesky<1>, detail::BlockCholesky<2>, detail::BlockCholesky<3>> chol;
  int b;                              // the block size
  std::vector<int> col_ptr, row_idx;  // block pattern of P H P^T (upper)
  std::vector<int> target;            // values[k] goes to blocks[target[k]]
  std::vector<double> blocks;         // b^2 per block of the pattern
  bool analysed = false;

  BlockFactor(detail::PermutedPattern permuted, int block)
      : b(block),
        col_ptr(std::move(permuted.col_ptr)),
        row_idx(std::move(permuted.row_idx)),
        target(std::move(permuted.target)),
        blocks(static_cast<std::size_t>(block * block) * row_idx.size(), 0.0) {
    if (b == 1) chol.emplace<0>();
    if (b == 2) chol.emplace<1>();
    if (b == 3) chol.emplace<2>();
  }
  // Analyses on the first call (returns true then).
  bool Analyze(int nb) {
    if (analysed) return false;
    std::visit([&](auto& c) { c.Analyze(nb, col_ptr, row_idx); }, chol);
    analysed = true;
    return true;
  }
  // Scatters `values` and factorises.
  bool Factorize(const std::vector<double>& values) {
    for (std::size_t k = 0; k < values.size(); ++k) blocks[target[k]] = values[k];
    return std::visit([&](auto& c) { return c.Factorize(blocks); }, chol);
  }
  void Solve(std::span<double> x) const {
    std::visit([&](const auto& c) { c.Solve(x); }, chol);
  }
  long nonzeros() const {
    return std::visit([](const auto& c) { return c.nonzeros(); }, chol);
  }
  std::vector<int> column_block_counts() const {
    return std::visit([](const auto& c) { return c.column_block_counts(); }, chol);
  }
  // 3x3 blocks only.
  std::vector<Eigen::Matrix3d> InverseDiagonalBlocks() const {
    return std::get<2>(chol).InverseDiagonalBlocks();
  }
};

// What a supernodal factorisation needs to build a BlockFactor of the same matrix for
// InverseDiagonalBlocks: the caller's pattern (the ordering is Impl::taken).
struct BlockSource {
  detail::BlockPattern bp;
  std::vector<int> col_ptr, row_idx;
};

struct SparseCholesky::Impl {
  FactorMethod method;
  FillOrdering requested_ordering;
  BlockOrdering taken;  // the block ordering
  cholmod_common c{};
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense* B = nullptr;
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  std::vector<int> perm;       // permuted unknown k is original unknown perm[k]
  std::vector<double> values;  // the caller's values, in the caller's pattern order
  std::vector<int> target;     // values[k] goes to A->x[target[k]] (A = P H P^T, upper)
  int n = 0;
  int analyses = 0;
  double analysis_s = 0.0;
  bool factor_ok = false;
  bool supernodal = false;              // CHOLMOD's factorisation is the supernodal one
  std::unique_ptr<BlockFactor> block;   // the factorisation, with FactorMethod::kBlock
  std::unique_ptr<BlockSource> block_source;  // supernodal: for InverseDiagonalBlocks
  std::unique_ptr<BlockFactor> marginals;     // built from block_source on demand
  std::vector<double> work;  // a right-hand side in the permuted order
  bool patterned = false;    // SetPattern was called

  Impl(FactorMethod m, FillOrdering o) : method(m), requested_ordering(o) {
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = nullptr;
  }
  ~Impl() {
    FreeAll();
    cholmod_finish(&c);
  }
  void FreeAll() {
    if (A) cholmod_free_sparse(&A, &c);
    if (L) cholmod_free_factor(&L, &c);
    if (B) cholmod_free_dense(&B, &c);
    if (X) cholmod_free_dense(&X, &c);
    if (Y) cholmod_free_dense(&Y, &c);
    if (E) cholmod_free_dense(&E, &c);
    factor_ok = false;
    block.reset();
    block_source.reset();
    marginals.reset();
  }
  // The permuted matrix CHOLMOD factorises in its natural order.
  void SetCholmodPattern(const detail::PermutedPattern& permuted);
};

SparseCholesky::SparseCholesky(FactorMethod method, FillOrdering ordering)
    : impl_(std::make_unique<Impl>(method, ordering)) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::SetPattern(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                                int block) {
  SetPatternWith(n, col_ptr, row_idx, block, nullptr);
}

void SparseCholesky::SetPattern(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                                int block, const BlockOrdering& ordering) {
  SetPatternWith(n, col_ptr, row_idx, block, &ordering);
}

// CHOLMOD's simplicial factorisation of an upper-triangle matrix with a fill-reducing
// permutation P transposes it twice into fresh memory on every call (cholmod_factorize.c);
// with the natural ordering it reads the matrix as it is. So the permutation is applied here,
// once per pattern: A holds the upper triangle of P H P^T (the block factorisation its 3x3
// blocks), and each Factorize only scatters the new values through `target`.
void SparseCholesky::SetPatternWith(int n, std::span<const int> col_ptr,
                                    std::span<const int> row_idx, int block,
                                    const BlockOrdering* given) {
  Impl& m = *impl_;
  if (n < 0 || block <= 0 || n % block != 0 || col_ptr.size() != static_cast<std::size_t>(n) + 1 ||
      row_idx.size() < static_cast<std::size_t>(col_ptr[n])) {
    throw Error("SparseCholesky::SetPattern: inconsistent pattern");
  }
  if (m.method == FactorMethod::kBlock && block > 3) {
    throw Error("SparseCholesky: the block factorisation needs 1x1, 2x2 or 3x3 blocks");
  }
  if (given != nullptr && !detail::IsPermutation(given->perm, n / block)) {
    throw Error("SparseCholesky::SetPattern: the given ordering is not a permutation of the " +
                std::to_string(n / block) + " blocks");
  }
  m.FreeAll();
  m.patterned = false;
  m.n = n;
  m.values.assign(static_cast<std::size_t>(col_ptr[n]), 0.0);
  detail::BlockPattern bp = detail::BlockPatternOf(n, col_ptr, row_idx, block);
  m.taken = given != nullptr ? *given : detail::ChooseBlockOrdering(bp, m.requested_ordering, block);
  m.perm = detail::ExpandBlockPermutation(m.taken.perm, block);
  m.supernodal = m.method == FactorMethod::kSupernodal;
  if (m.method == FactorMethod::kBlock || (m.method == FactorMethod::kAuto && block == 3)) {
    m.block = std::make_unique<BlockFactor>(
        detail::PermuteBlocks(bp, m.taken.perm, col_ptr, row_idx, block), block);
    m.work.assign(static_cast<std::size_t>(n), 0.0);
  } else {
    m.SetCholmodPattern(detail::PermuteUpper(n, col_ptr, row_idx, m.perm));
    if (m.supernodal && block == 3) {
      m.block_source = std::make_unique<BlockSource>(
          BlockSource{std::move(bp),
                      {col_ptr.begin(), col_ptr.begin() + n + 1},
                      {row_idx.begin(), row_idx.begin() + col_ptr[n]}});
    }
  }
  m.patterned = true;
}

void SparseCholesky::Impl::SetCholmodPattern(const detail::PermutedPattern& permuted) {
  const std::size_t nnz = values.size();
  A = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL, &c);
  if (A == nullptr) throw Error("CHOLMOD could not allocate the matrix");
  std::copy(permuted.col_ptr.begin(), permuted.col_ptr.end(), static_cast<int*>(A->p));
  std::copy(permuted.row_idx.begin(), permuted.row_idx.end(), static_cast<int*>(A->i));
  target = permuted.target;
  if (nnz > 0) std::fill_n(static_cast<double*>(A->x), nnz, 0.0);
  B = cholmod_zeros(n, 1, CHOLMOD_REAL, &c);
}

std::span<double> SparseCholesky::values() {
  if (!impl_->patterned) return {};
  return impl_->values;
}

bool SparseCholesky::Factorize() {
  Impl& m = *impl_;
  if (!m.patterned) throw Error("SparseCholesky::Factorize before SetPattern");
  if (m.block) {
    const auto t0 = std::chrono::steady_clock::now();
    if (m.block->Analyze(m.n / m.block->b)) {
      ++m.analyses;
      m.analysis_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    m.factor_ok = m.block->Factorize(m.values);
    return m.factor_ok;
  }
  if (m.marginals) m.marginals.reset();  // stale once the values change
  if (m.L == nullptr) {
    const auto t0 = std::chrono::steady_clock::now();
    m.c.nmethods = 1;
    m.c.method[0].ordering = CHOLMOD_NATURAL;  // A is already permuted
    m.c.postorder = 0;                         // and AMD and METIS orders are postordered
    m.c.supernodal = m.supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    m.c.final_ll = 0;
    m.L = cholmod_analyze(m.A, &m.c);
    if (m.L == nullptr) throw Error("CHOLMOD symbolic analysis failed");
    ++m.analyses;
    m.analysis_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  double* x = static_cast<double*>(m.A->x);
  for (std::size_t k = 0; k < m.values.size(); ++k) x[m.target[k]] = m.values[k];
  cholmod_factorize(m.A, m.L, &m.c);
  m.factor_ok = m.c.status == CHOLMOD_OK && m.L->minor == m.L->n;
  return m.factor_ok;
}

void SparseCholesky::Solve(std::span<const double> rhs, std::span<double> x) {
  Impl& m = *impl_;
  if (!m.factor_ok) throw Error("SparseCholesky::Solve without a valid factor");
  if (rhs.size() != static_cast<std::size_t>(m.n) || x.size() != rhs.size()) {
    throw Error("SparseCholesky::Solve: size mismatch");
  }
  if (m.block) {
    for (int k = 0; k < m.n; ++k) m.work[k] = rhs[m.perm[k]];
    m.block->Solve(m.work);
    for (int k = 0; k < m.n; ++k) x[m.perm[k]] = m.work[k];
    return;
  }
  double* b = static_cast<double*>(m.B->x);
  for (int k = 0; k < m.n; ++k) b[k] = rhs[m.perm[k]];
  if (!cholmod_solve2(CHOLMOD_A, m.L, m.B, nullptr, &m.X, nullptr, &m.Y, &m.E, &m.c)) {
    throw Error("CHOLMOD solve failed");
  }
  const double* y = static_cast<const double*>(m.X->x);
  for (int k = 0; k < m.n; ++k) x[m.perm[k]] = y[k];
}

Eigen::MatrixXd SparseCholesky::Solve(const Eigen::MatrixXd& rhs) {
  Impl& m = *impl_;
  if (!m.factor_ok) throw Error("SparseCholesky::Solve without a valid factor");
  if (rhs.rows() != m.n) throw Error("SparseCholesky::Solve: size mismatch");
  if (m.block) {
    Eigen::MatrixXd out(m.n, rhs.cols());
    for (Eigen::Index c = 0; c < rhs.cols(); ++c) {
      for (int k = 0; k < m.n; ++k) m.work[k] = rhs(m.perm[k], c);
      m.block->Solve(m.work);
      for (int k = 0; k < m.n; ++k) out(m.perm[k], c) = m.work[k];
    }
    return out;
  }
  cholmod_dense* b = cholmod_allocate_dense(m.n, rhs.cols(), m.n, CHOLMOD_REAL, &m.c);
  if (b == nullptr) throw Error("CHOLMOD could not allocate the right-hand sides");
  double* bx = static_cast<double*>(b->x);
  for (Eigen::Index c = 0; c < rhs.cols(); ++c) {
    for (int k = 0; k < m.n; ++k) bx[c * m.n + k] = rhs(m.perm[k], c);
  }
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, m.L, b, &m.c);
  cholmod_free_dense(&b, &m.c);
  if (x == nullptr) throw Error("CHOLMOD solve failed");
  Eigen::MatrixXd out(m.n, rhs.cols());
  const double* xx = static_cast<const double*>(x->x);
  for (Eigen::Index c = 0; c < rhs.cols(); ++c) {
    for (int k = 0; k < m.n; ++k) out(m.perm[k], c) = xx[c * m.n + k];
  }
  cholmod_free_dense(&x, &m.c);
  return out;
}

std::vector<Eigen::Matrix3d> SparseCholesky::InverseDiagonalBlocks() {
  Impl& m = *impl_;
  if (!m.factor_ok) throw Error("SparseCholesky::InverseDiagonalBlocks without a valid factor");
  if (m.n % 3 != 0) throw Error("SparseCholesky::InverseDiagonalBlocks needs 3x3 blocks");
  const int nb = m.n / 3;
  std::vector<Eigen::Matrix3d> out(static_cast<std::size_t>(nb));
  if (m.block_source && !m.marginals) {
    // CHOLMOD has no selected inversion: the supernodal case factorises by blocks once for it.
    const BlockSource& src = *m.block_source;
    m.marginals = std::make_unique<BlockFactor>(
        detail::PermuteBlocks(src.bp, m.taken.perm, src.col_ptr, src.row_idx, 3), 3);
    m.marginals->Analyze(nb);
    if (!m.marginals->Factorize(m.values)) {
      m.marginals.reset();
      throw Error("SparseCholesky::InverseDiagonalBlocks: the block factorisation failed");
    }
  }
  const BlockFactor* by_blocks = m.block && m.block->b == 3 ? m.block.get() : m.marginals.get();
  if (by_blocks != nullptr) {
    const std::vector<Eigen::Matrix3d> permuted = by_blocks->InverseDiagonalBlocks();
    for (int k = 0; k < nb; ++k) out[m.perm[3 * k] / 3] = permuted[k];
    return out;
  }
  // CHOLMOD: three solves per block (for comparison and small problems).
  for (int k = 0; k < nb; ++k) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(m.n, 3);
    e.block<3, 3>(3 * k, 0).setIdentity();
    out[k] = Solve(e).block<3, 3>(3 * k, 0);
  }
  return out;
}

int SparseCholesky::dimension() const { return impl_->n; }
int SparseCholesky::analyses() const { return impl_->analyses; }
long SparseCholesky::factor_nonzeros() const {
  if (impl_->block) return impl_->block->analysed ? impl_->block->nonzeros() : 0;
  if (impl_->L == nullptr) return 0;
  if (impl_->L->is_super) return static_cast<long>(impl_->L->xsize);
  const int* colcount = static_cast<const int*>(impl_->L->nz);
  long total = 0;
  for (std::size_t j = 0; j < impl_->L->n; ++j) total += colcount[j];
  return total;
}
double SparseCholesky::factor_flops() const {
  const auto squares = [](double top, int columns) {  // sum of c^2, c = top, top - 1, ...
    double f = 0.0;
    for (int k = 0; k < columns; ++k) f += (top - k) * (top - k);
    return f;
  };
  double flops = 0.0;
  if (impl_->block) {
    if (!impl_->block->analysed) return 0.0;
    const int b = impl_->block->b;
    for (int count : impl_->block->column_block_counts()) flops += squares(1.0 * b * count, b);
    return flops;
  }
  const cholmod_factor* L = impl_->L;
  if (L == nullptr) return 0.0;
  if (L->is_super) {
    const int* super = static_cast<const int*>(L->super);
    const int* pi = static_cast<const int*>(L->pi);
    for (std::size_t s = 0; s < L->nsuper; ++s) {
      flops += squares(pi[s + 1] - pi[s], super[s + 1] - super[s]);
    }
    return flops;
  }
  const int* colcount = static_cast<const int*>(L->nz);
  for (std::size_t j = 0; j < L->n; ++j) flops += static_cast<double>(colcount[j]) * colcount[j];
  return flops;
}
bool SparseCholesky::supernodal() const { return impl_->L != nullptr && impl_->L->is_super; }
const char* SparseCholesky::method_name() const {
  if (impl_->block) {
    static constexpr const char* kNames[] = {"block 1x1", "block 2x2", "block 3x3"};
    return kNames[impl_->block->b - 1];
  }
  return supernodal() ? "CHOLMOD supernodal" : "CHOLMOD simplicial";
}
FillOrdering SparseCholesky::ordering() const { return impl_->taken.ordering; }
const BlockOrdering& SparseCholesky::block_ordering() const { return impl_->taken; }
double SparseCholesky::analysis_seconds() const { return impl_->analysis_s; }

}  // namespace slam2d
