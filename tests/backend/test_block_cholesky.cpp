// SPDX-License-Identifier: MIT
// The 3x3-block Cholesky (FactorMethod::kBlock) against dense Eigen answers and against
// CHOLMOD on random block-sparse matrices and on pose graphs; the fill-reducing orderings.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/sparse_cholesky.h"
#include "slam2d/core/error.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

// A symmetric matrix on nb 3x3 blocks: block pairs (i, j) from `pairs` are coupled by a random
// positive semi-definite term, every diagonal gets `shift` * I; stored as its upper triangle in
// compressed columns, each pattern block whole (the diagonal block's upper triangle).
struct BlockMatrix {
  int n = 0;
  std::vector<int> col_ptr, row_idx;
  std::vector<double> values;
  Eigen::MatrixXd dense;
};

BlockMatrix MakeBlockMatrix(int nb, const std::vector<std::pair<int, int>>& pairs, double shift,
                            unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  BlockMatrix m;
  m.n = 3 * nb;
  m.dense = shift * Eigen::MatrixXd::Identity(m.n, m.n);
  std::vector<std::set<int>> block_rows(static_cast<std::size_t>(nb));
  for (int j = 0; j < nb; ++j) block_rows[j].insert(j);
  for (auto [a, b] : pairs) {
    Eigen::Matrix<double, 3, 6> jac;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 6; ++c) jac(r, c) = nd(rng);
    }
    const Eigen::Matrix<double, 6, 6> h = jac.transpose() * jac;
    const int idx[2] = {a, b};
    for (int u = 0; u < 2; ++u) {
      for (int v = 0; v < 2; ++v) {
        m.dense.block<3, 3>(3 * idx[u], 3 * idx[v]) += h.block<3, 3>(3 * u, 3 * v);
      }
    }
    block_rows[std::max(a, b)].insert(std::min(a, b));
  }
  m.col_ptr.push_back(0);
  for (int c = 0; c < m.n; ++c) {
    for (int rb : block_rows[c / 3]) {
      for (int r = 3 * rb; r < 3 * rb + 3 && r <= c; ++r) {
        m.row_idx.push_back(r);
        m.values.push_back(m.dense(r, c));
      }
    }
    m.col_ptr.push_back(static_cast<int>(m.row_idx.size()));
  }
  return m;
}

std::vector<std::pair<int, int>> RandomPairs(int nb, int extra, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, nb - 1);
  std::vector<std::pair<int, int>> pairs;
  for (int k = 1; k < nb; ++k) pairs.emplace_back(k - 1, k);  // a chain, as odometry
  for (int e = 0; e < extra; ++e) {
    const int a = pick(rng), b = pick(rng);
    if (a != b) pairs.emplace_back(a, b);
  }
  return pairs;
}

SparseCholesky Factor(const BlockMatrix& m, FactorMethod method, bool* ok) {
  SparseCholesky chol(method);
  chol.SetPattern(m.n, m.col_ptr, m.row_idx, 3);
  std::copy(m.values.begin(), m.values.end(), chol.values().begin());
  *ok = chol.Factorize();
  return chol;
}

Eigen::VectorXd Solve(SparseCholesky& chol, const Eigen::VectorXd& b) {
  Eigen::VectorXd x(b.size());
  chol.Solve({b.data(), static_cast<std::size_t>(b.size())},
             {x.data(), static_cast<std::size_t>(x.size())});
  return x;
}

TEST(BlockCholesky, SolvesLikeDenseCholeskyOnRandomBlockMatrices) {
  struct Case {
    int nb, extra;
  };
  // One block; a plain chain; sparse loops; a nearly dense matrix (much fill).
  for (const Case c : {Case{1, 0}, Case{30, 0}, Case{60, 25}, Case{150, 120}, Case{12, 60}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const BlockMatrix m = MakeBlockMatrix(c.nb, RandomPairs(c.nb, c.extra, seed), 0.5, seed);
      bool ok = false;
      SparseCholesky chol = Factor(m, FactorMethod::kBlock, &ok);
      ASSERT_TRUE(ok) << c.nb << " blocks, seed " << seed;
      EXPECT_STREQ(chol.method_name(), "block 3x3");
      std::mt19937 rng(seed + 100);
      std::normal_distribution<double> nd(0.0, 1.0);
      Eigen::MatrixXd b(m.n, 3);
      for (Eigen::Index k = 0; k < b.size(); ++k) b.data()[k] = nd(rng);
      const Eigen::MatrixXd expected = m.dense.llt().solve(b);
      const Eigen::VectorXd x = Solve(chol, b.col(0));
      EXPECT_LT((x - expected.col(0)).norm(), 1e-10 * expected.col(0).norm())
          << c.nb << " blocks, seed " << seed;
      const Eigen::MatrixXd X = chol.Solve(b);  // several right-hand sides
      EXPECT_LT((X - expected).norm(), 1e-10 * expected.norm());
    }
  }
}

// The same matrices read as 1x1 or 2x2 blocks where their size allows (LAGO's systems): the
// block factorisation of any block size solves them as dense Cholesky does.
TEST(BlockCholesky, SolvesWithOneAndTwoUnknownBlocks) {
  for (const int block : {1, 2}) {
    const int nb = 3 * 24;  // 3 * nb unknowns: a multiple of 1 and of 2 when nb is even
    const BlockMatrix m = MakeBlockMatrix(nb, RandomPairs(nb, nb / 3, 17), 0.5, 17);
    SparseCholesky chol(FactorMethod::kBlock);
    chol.SetPattern(m.n, m.col_ptr, m.row_idx, block);
    std::copy(m.values.begin(), m.values.end(), chol.values().begin());
    ASSERT_TRUE(chol.Factorize());
    EXPECT_STREQ(chol.method_name(), block == 1 ? "block 1x1" : "block 2x2");
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0);
    const Eigen::VectorXd expected = m.dense.llt().solve(b);
    EXPECT_LT((Solve(chol, b) - expected).norm(), 1e-10 * expected.norm()) << block;
    SparseCholesky cholmod(FactorMethod::kSimplicial);
    cholmod.SetPattern(m.n, m.col_ptr, m.row_idx, block);
    std::copy(m.values.begin(), m.values.end(), cholmod.values().begin());
    ASSERT_TRUE(cholmod.Factorize());
    if (block == 1) {  // the scalar pattern: CHOLMOD's fill, entry for entry
      EXPECT_EQ(chol.factor_nonzeros(), cholmod.factor_nonzeros());
      EXPECT_DOUBLE_EQ(chol.factor_flops(), cholmod.factor_flops());
    } else {  // 2x2 blocks across these 3x3 ones also store some zeros
      EXPECT_GE(chol.factor_nonzeros(), cholmod.factor_nonzeros());
    }
  }
}

TEST(BlockCholesky, SelectedInversionGivesTheDiagonalBlocksOfTheInverse) {
  for (const int nb : {1, 2, 40, 120}) {
    const BlockMatrix m = MakeBlockMatrix(nb, RandomPairs(nb, nb / 2, 13), 0.5, 13);
    const Eigen::MatrixXd inverse = m.dense.inverse();
    // Supernodal: by a block factorisation of the same matrix, made for it.
    for (FactorMethod method :
         {FactorMethod::kBlock, FactorMethod::kSimplicial, FactorMethod::kSupernodal}) {
      bool ok = false;
      SparseCholesky chol = Factor(m, method, &ok);
      ASSERT_TRUE(ok);
      const std::vector<Eigen::Matrix3d> blocks = chol.InverseDiagonalBlocks();
      ASSERT_EQ(blocks.size(), static_cast<std::size_t>(nb));
      for (int k = 0; k < nb; ++k) {
        const Eigen::Matrix3d expected = inverse.block<3, 3>(3 * k, 3 * k);
        EXPECT_LT((blocks[k] - expected).norm(), 1e-10 * expected.norm())
            << chol.method_name() << ", " << nb << " blocks, block " << k;
      }
    }
  }
}

TEST(BlockCholesky, HasCholmodsFillOnTheSameOrdering) {
  // Both factor P A P^T with the same block-AMD P, so L has the same nonzeros (counted as
  // CHOLMOD's simplicial factor stores them: the lower triangle).
  const BlockMatrix m = MakeBlockMatrix(200, RandomPairs(200, 80, 9), 0.5, 9);
  bool ok_block = false, ok_cholmod = false;
  const SparseCholesky block = Factor(m, FactorMethod::kBlock, &ok_block);
  const SparseCholesky cholmod = Factor(m, FactorMethod::kSimplicial, &ok_cholmod);
  ASSERT_TRUE(ok_block && ok_cholmod);
  EXPECT_STREQ(cholmod.method_name(), "CHOLMOD simplicial");
  EXPECT_EQ(block.factor_nonzeros(), cholmod.factor_nonzeros());
  EXPECT_GT(block.factor_nonzeros(), static_cast<long>(m.values.size()));  // there is fill
}

// A chain of nb blocks has no fill under any ordering that eliminates from an end (AMD's on a
// path): nb - 1 block columns of L hold two blocks (scalar column counts 6, 5, 4), the last
// one (3, 2, 1); the flop count sum |L(:, j)|^2 follows. CHOLMOD's simplicial and the block
// factorisation count exactly that; the supernodal one more, as it amalgamates supernodes
// and computes their explicit zeros too.
TEST(BlockCholesky, CountsTheFactorisationsFlops) {
  const int nb = 50;
  std::vector<std::pair<int, int>> chain;
  for (int k = 0; k + 1 < nb; ++k) chain.emplace_back(k, k + 1);
  const BlockMatrix m = MakeBlockMatrix(nb, chain, 0.5, 4);
  const double expected = (nb - 1) * (36.0 + 25.0 + 16.0) + (9.0 + 4.0 + 1.0);
  for (FactorMethod method :
       {FactorMethod::kBlock, FactorMethod::kSimplicial, FactorMethod::kSupernodal}) {
    bool ok = false;
    const SparseCholesky chol = Factor(m, method, &ok);
    ASSERT_TRUE(ok);
    if (method == FactorMethod::kSupernodal) {
      EXPECT_GT(chol.factor_flops(), expected);
    } else {
      EXPECT_DOUBLE_EQ(chol.factor_flops(), expected) << ToString(method);
    }
  }
}

// A side x side lattice of 3x3 blocks, each coupled to its right and lower neighbours, as a
// large graph of many revisits is: stored by blocks (no dense copy), with A x by blocks.
struct LatticeMatrix {
  int n = 0;
  std::vector<int> col_ptr, row_idx;
  std::vector<double> values;
  std::map<std::pair<int, int>, Eigen::Matrix3d> upper;  // (i, j), i <= j

  Eigen::VectorXd Times(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    for (const auto& [ij, b] : upper) {
      const auto [i, j] = ij;
      y.segment<3>(3 * i) += b * x.segment<3>(3 * j);
      if (i != j) y.segment<3>(3 * j) += b.transpose() * x.segment<3>(3 * i);
    }
    return y;
  }
};

LatticeMatrix MakeLattice(int side, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  LatticeMatrix m;
  const int nb = side * side;
  m.n = 3 * nb;
  for (int k = 0; k < nb; ++k) m.upper[{k, k}] = 0.5 * Eigen::Matrix3d::Identity();
  const auto couple = [&](int a, int b) {
    Eigen::Matrix<double, 3, 6> jac;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c) jac(r, c) = nd(rng);
    const Eigen::Matrix<double, 6, 6> h = jac.transpose() * jac;
    // (A new Eigen matrix is uninitialised: each block starts from zero explicitly.)
    const auto at = [&](int i, int j) -> Eigen::Matrix3d& {
      return m.upper.try_emplace({i, j}, Eigen::Matrix3d::Zero()).first->second;
    };
    at(a, a) += h.topLeftCorner<3, 3>();
    at(b, b) += h.bottomRightCorner<3, 3>();
    at(a, b) += h.topRightCorner<3, 3>();  // a < b
  };
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const int k = r * side + c;
      if (c + 1 < side) couple(k, k + 1);
      if (r + 1 < side) couple(k, k + side);
    }
  }
  // Compressed columns of the upper triangle: column c holds the blocks (i, c / 3), i <= c / 3,
  // in block-row order (the map's order by (i, j) is by rows; gather by column first).
  std::vector<std::vector<std::pair<int, const Eigen::Matrix3d*>>> by_column(nb);
  for (const auto& [ij, b] : m.upper) by_column[ij.second].emplace_back(ij.first, &b);
  m.col_ptr.push_back(0);
  for (int c = 0; c < m.n; ++c) {
    for (const auto& [rb, b] : by_column[c / 3]) {
      for (int r = 3 * rb; r < 3 * rb + 3 && r <= c; ++r) {
        m.row_idx.push_back(r);
        m.values.push_back((*b)(r - 3 * rb, c % 3));
      }
    }
    m.col_ptr.push_back(static_cast<int>(m.row_idx.size()));
  }
  return m;
}

SparseCholesky FactorLattice(const LatticeMatrix& m, FactorMethod method, FillOrdering ordering) {
  SparseCholesky chol(method, ordering);
  chol.SetPattern(m.n, m.col_ptr, m.row_idx, 3);
  std::copy(m.values.begin(), m.values.end(), chol.values().begin());
  EXPECT_TRUE(chol.Factorize());
  return chol;
}

// Nested dissection and AMD factorise the same matrix with every factorisation: each solve's
// residual is at rounding level, and each reports the ordering it took.
TEST(FillOrdering, EveryOrderingAndFactorisationSolvesTheSystem) {
  const LatticeMatrix m = MakeLattice(24, 3);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0);
  for (FillOrdering ordering : {FillOrdering::kAmd, FillOrdering::kNestedDissection}) {
    for (FactorMethod method :
         {FactorMethod::kBlock, FactorMethod::kSimplicial, FactorMethod::kSupernodal}) {
      SparseCholesky chol = FactorLattice(m, method, ordering);
      EXPECT_EQ(chol.ordering(), ordering);
      const Eigen::VectorXd x = Solve(chol, b);
      EXPECT_LT((m.Times(x) - b).norm(), 1e-10 * b.norm())
          << ToString(method) << ", " << ToString(ordering);
    }
  }
}

// On a 2-D lattice nested dissection needs fewer flops than AMD (George 1973: O(n^1.5)
// against AMD's worse growth on grids), and from kNestedDissectionMinFlops kAuto takes the
// cheaper of the two, counted by the factors themselves. Small matrices keep AMD.
TEST(FillOrdering, AutoTakesTheCheaperOrderingOnLargeGraphs) {
  const LatticeMatrix small = MakeLattice(10, 5);
  EXPECT_EQ(FactorLattice(small, FactorMethod::kBlock, FillOrdering::kAuto).ordering(),
            FillOrdering::kAmd);
  const LatticeMatrix m = MakeLattice(100, 7);  // AMD: about 2x kNestedDissectionMinFlops
  const SparseCholesky amd = FactorLattice(m, FactorMethod::kBlock, FillOrdering::kAmd);
  const SparseCholesky nd = FactorLattice(m, FactorMethod::kBlock, FillOrdering::kNestedDissection);
  SparseCholesky automatic = FactorLattice(m, FactorMethod::kAuto, FillOrdering::kAuto);
  ASSERT_GE(amd.factor_flops(), kNestedDissectionMinFlops);
  EXPECT_LT(nd.factor_flops(), amd.factor_flops());
  EXPECT_EQ(automatic.ordering(), FillOrdering::kNestedDissection);
  EXPECT_DOUBLE_EQ(automatic.factor_flops(), std::min(amd.factor_flops(), nd.factor_flops()));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0);
  EXPECT_LT((m.Times(Solve(automatic, b)) - b).norm(), 1e-10 * b.norm());
}

// An ordering taken by one factorisation serves another matrix of the same graph of blocks
// (LAGO's systems share one): the factor is the same as with the ordering computed afresh.
TEST(FillOrdering, AGivenOrderingIsTakenAsItIs) {
  const LatticeMatrix m = MakeLattice(16, 9);
  const SparseCholesky first = FactorLattice(m, FactorMethod::kBlock, FillOrdering::kNestedDissection);
  SparseCholesky again(FactorMethod::kSimplicial, FillOrdering::kAmd);
  again.SetPattern(m.n, m.col_ptr, m.row_idx, 3, first.block_ordering());
  std::copy(m.values.begin(), m.values.end(), again.values().begin());
  ASSERT_TRUE(again.Factorize());
  EXPECT_EQ(again.ordering(), FillOrdering::kNestedDissection);
  EXPECT_EQ(again.block_ordering().perm, first.block_ordering().perm);
  EXPECT_EQ(again.factor_nonzeros(), first.factor_nonzeros());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0);
  EXPECT_LT((m.Times(Solve(again, b)) - b).norm(), 1e-10 * b.norm());
  BlockOrdering bad = first.block_ordering();
  bad.perm[0] = bad.perm[1];
  EXPECT_THROW(again.SetPattern(m.n, m.col_ptr, m.row_idx, 3, bad), Error);
  bad.perm.pop_back();
  EXPECT_THROW(again.SetPattern(m.n, m.col_ptr, m.row_idx, 3, bad), Error);
}

TEST(FillOrdering, NamesRoundTrip) {
  for (FillOrdering o : kFillOrderings) {
    EXPECT_EQ(ParseFillOrdering(ToString(o)), o);
  }
  EXPECT_THROW(ParseFillOrdering("METIS"), Error);
  EXPECT_THROW(ParseFillOrdering(""), Error);
}

TEST(BlockCholesky, ReportsIndefiniteAndNonFiniteMatricesAndRecovers) {
  BlockMatrix m = MakeBlockMatrix(40, RandomPairs(40, 20, 4), 0.5, 4);
  SparseCholesky chol(FactorMethod::kBlock);
  chol.SetPattern(m.n, m.col_ptr, m.row_idx, 3);
  const auto load = [&](const std::vector<double>& v) {
    std::copy(v.begin(), v.end(), chol.values().begin());
  };
  // A strongly negative diagonal entry somewhere in the middle: not positive definite.
  std::vector<double> bad = m.values;
  const int col = 3 * 20 + 1;
  bad[static_cast<std::size_t>(m.col_ptr[col + 1] - 1)] = -50.0;  // A(col, col)
  load(bad);
  EXPECT_FALSE(chol.Factorize());
  EXPECT_THROW(chol.Solve(Eigen::MatrixXd::Zero(m.n, 1)), Error);
  std::vector<double> nan = m.values;
  nan[nan.size() / 2] = std::numeric_limits<double>::quiet_NaN();
  load(nan);
  EXPECT_FALSE(chol.Factorize());
  // The same pattern with good values again: the failed attempts left nothing behind.
  load(m.values);
  ASSERT_TRUE(chol.Factorize());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0);
  const Eigen::VectorXd expected = m.dense.llt().solve(b);
  EXPECT_LT((Solve(chol, b) - expected).norm(), 1e-10 * expected.norm());
}

TEST(BlockCholesky, NeedsBlocksOfThreeOrFewer) {
  const BlockMatrix m = MakeBlockMatrix(5, RandomPairs(5, 2, 1), 0.5, 1);
  SparseCholesky block(FactorMethod::kBlock);
  EXPECT_THROW(block.SetPattern(m.n, m.col_ptr, m.row_idx, 5), Error);
  EXPECT_THROW(block.Factorize(), Error);  // no pattern was taken
  EXPECT_TRUE(block.values().empty());
  // kAuto falls back to CHOLMOD for other block sizes.
  SparseCholesky automatic(FactorMethod::kAuto);
  automatic.SetPattern(m.n, m.col_ptr, m.row_idx, 1);
  std::copy(m.values.begin(), m.values.end(), automatic.values().begin());
  ASSERT_TRUE(automatic.Factorize());
  EXPECT_STREQ(automatic.method_name(), "CHOLMOD simplicial");
}

TEST(BlockCholesky, FactorMethodNamesRoundTrip) {
  for (FactorMethod m : kFactorMethods) {
    EXPECT_EQ(ParseFactorMethod(ToString(m)), m);
  }
  EXPECT_THROW(ParseFactorMethod("Block"), Error);
  EXPECT_THROW(ParseFactorMethod(""), Error);
}

TEST(BlockCholesky, OptimisesLikeCholmod) {
  std::mt19937 rng(21);
  PoseGraph start = testing::MakeLoop(120, 15.0, &rng, 0.05);
  testing::Perturb(start, rng, 0.5, 0.1);
  for (Solver solver : {Solver::kGaussNewton, Solver::kLevenbergMarquardt}) {
    PoseGraph a = start, b = start;
    OptimizerOptions o;
    o.solver = solver;
    o.factor_method = FactorMethod::kBlock;
    const OptimizationSummary sa = Optimize(a, o);
    o.factor_method = FactorMethod::kSimplicial;
    const OptimizationSummary sb = Optimize(b, o);
    ASSERT_TRUE(sa.converged && sb.converged);
    EXPECT_STREQ(sa.factorization, "block 3x3");
    EXPECT_NEAR(sa.final_chi2, sb.final_chi2, 1e-9 * sb.final_chi2);
    for (std::size_t i = 0; i < a.numNodes(); ++i) {
      EXPECT_LT((a.nodes()[i].pose.vector() - b.nodes()[i].pose.vector()).norm(), 1e-7);
    }
  }
}

}  // namespace
}  // namespace slam2d
