// SPDX-License-Identifier: MIT
// Conjugate gradients, the symmetric product and the permuted CHOLMOD factor against dense
// Eigen answers on the normal equations of a random loop.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "slam2d/backend/graph_check.h"
#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/pcg.h"
#include "slam2d/backend/sparse_cholesky.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

struct System {
  NormalEquations eq;
  Eigen::MatrixXd dense;
};

System LoopSystem(int nodes, unsigned seed) {
  std::mt19937 rng(seed);
  PoseGraph g = testing::MakeLoop(nodes, 10.0, &rng, 0.05);
  testing::Perturb(g, rng, 0.3, 0.05);
  NormalEquations eq(g, ChooseFixedNodes(g, false));
  eq.Fill(g, KernelSet{});
  Eigen::MatrixXd dense = eq.DenseH();
  return {std::move(eq), std::move(dense)};
}

Eigen::VectorXd Random(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v[k] = nd(rng);
  return v;
}

TEST(Pcg, SymmetricUpperProductEqualsDenseProduct) {
  const System sys = LoopSystem(60, 1);
  const Eigen::VectorXd x = Random(sys.dense.rows(), 2);
  Eigen::VectorXd y;
  MultiplySymmetricUpper(sys.eq.col_ptr(), sys.eq.row_idx(), sys.eq.values(), x, y);
  EXPECT_LT((y - sys.dense * x).norm(), 1e-10 * (sys.dense * x).norm());
}

TEST(Pcg, PermutedCholeskySolvesLikeDenseLdlt) {
  const System sys = LoopSystem(80, 3);
  SparseCholesky chol;
  chol.SetPattern(sys.eq.dimension(), sys.eq.col_ptr(), sys.eq.row_idx(), 3);
  std::copy(sys.eq.values().begin(), sys.eq.values().end(), chol.values().begin());
  ASSERT_TRUE(chol.Factorize());
  const Eigen::VectorXd b = Random(sys.dense.rows(), 4);
  Eigen::VectorXd x(b.size());
  chol.Solve({b.data(), static_cast<std::size_t>(b.size())},
             {x.data(), static_cast<std::size_t>(x.size())});
  const Eigen::VectorXd expected = sys.dense.ldlt().solve(b);
  EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());
  // Several right-hand sides at once (the marginals' path).
  Eigen::MatrixXd B(b.size(), 2);
  B.col(0) = b;
  B.col(1) = Random(b.size(), 5);
  const Eigen::MatrixXd X = chol.Solve(B);
  EXPECT_LT((X - sys.dense.ldlt().solve(B)).norm(), 1e-9 * X.norm());
}

TEST(Pcg, ConvergesToTheDenseSolution) {
  const System sys = LoopSystem(40, 6);
  const Eigen::VectorXd b = Random(sys.dense.rows(), 7);
  const Eigen::VectorXd expected = sys.dense.ldlt().solve(b);
  const auto apply_a = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y = sys.dense * x; };
  // Jacobi preconditioner: converges, in at most n iterations in exact arithmetic.
  const Eigen::VectorXd inv_diag = sys.dense.diagonal().cwiseInverse();
  const auto jacobi = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    z = inv_diag.cwiseProduct(r);
  };
  PcgOptions o;
  o.max_iterations = 2000;
  o.relative_tolerance = 1e-12;
  o.stop_when_too_slow = false;
  Eigen::VectorXd x;
  const PcgResult r = SolvePcg(apply_a, jacobi, b, x, o);
  EXPECT_TRUE(r.converged) << r.relative_residual;
  EXPECT_LE(r.relative_residual, 1e-12);
  EXPECT_LT((x - expected).norm(), 1e-6 * expected.norm());

  // The exact inverse as preconditioner: one iteration.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt = sys.dense.ldlt();
  const auto exact = [&](const Eigen::VectorXd& r2, Eigen::VectorXd& z) { z = ldlt.solve(r2); };
  o.max_iterations = 3;
  o.relative_tolerance = 1e-10;
  const PcgResult one = SolvePcg(apply_a, exact, b, x, o);
  EXPECT_TRUE(one.converged);
  EXPECT_EQ(one.iterations, 1);
  EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());

  // Too few iterations: not converged, and said so; a zero right-hand side: x = 0 at once.
  o.max_iterations = 2;
  o.relative_tolerance = 1e-14;
  EXPECT_FALSE(SolvePcg(apply_a, jacobi, b, x, o).converged);
  const PcgResult zero = SolvePcg(apply_a, jacobi, Eigen::VectorXd::Zero(b.size()), x, o);
  EXPECT_TRUE(zero.converged);
  EXPECT_TRUE(x.isZero());
}

TEST(Pcg, GivesUpEarlyOnAPoorPreconditioner) {
  const System sys = LoopSystem(200, 8);
  const Eigen::VectorXd b = Random(sys.dense.rows(), 9);
  const auto apply_a = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y = sys.dense * x; };
  const auto identity = [](const Eigen::VectorXd& r, Eigen::VectorXd& z) { z = r; };
  PcgOptions o;  // 8 iterations to 1e-6: hopeless without preconditioning on this system
  Eigen::VectorXd x;
  const PcgResult r = SolvePcg(apply_a, identity, b, x, o);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.iterations, o.max_iterations);
}

}  // namespace
}  // namespace slam2d
