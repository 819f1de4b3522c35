// SPDX-License-Identifier: MIT
// LAGO against brute force: every wrap assignment of the loop closures solved densely, and the
// positions by a dense least-squares solve written from the residuals' definition.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "slam2d/backend/lago.h"
#include "slam2d/backend/normal_equations.h"
#include "../../bench/backend/manhattan_world.h"
#include "slam2d/backend/optimizer.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Dense heading least squares over nodes 1..n-1 (node 0 held at its heading) for the
// measurements dtheta_e + 2 pi k_e; returns the cost and writes the headings.
double DenseHeadings(const PoseGraph& g, const std::vector<double>& k, std::vector<double>& th) {
  const int n = static_cast<int>(g.numNodes());
  const int m = static_cast<int>(g.numEdges());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, n - 1);
  Eigen::VectorXd c(m);
  for (int e = 0; e < m; ++e) {
    const Edge& edge = g.edges()[static_cast<std::size_t>(e)];
    const int i = static_cast<int>(edge.from.value), j = static_cast<int>(edge.to.value);
    const double s = 1.0 / std::sqrt(edge.information.inverse()(2, 2));
    c[e] = s * (edge.measurement.theta() + kTwoPi * k[static_cast<std::size_t>(e)]);
    if (i > 0)
      a(e, i - 1) -= s;
    else
      c[e] += s * g.nodes()[0].pose.theta();
    if (j > 0)
      a(e, j - 1) += s;
    else
      c[e] -= s * g.nodes()[0].pose.theta();
  }
  const Eigen::VectorXd x = a.householderQr().solve(c);
  th.assign(static_cast<std::size_t>(n), g.nodes()[0].pose.theta());
  for (int i = 1; i < n; ++i) th[static_cast<std::size_t>(i)] = x[i - 1];
  return (a * x - c).squaredNorm();
}

// Dense positions over nodes 1..n-1 at headings th: residual R(th_i)^T (t_j - t_i) - dt_ij,
// weighted by U with U^T U = the translation block of the information.
Eigen::MatrixXd DensePositions(const PoseGraph& g, const std::vector<double>& th) {
  const int n = static_cast<int>(g.numNodes());
  const int m = static_cast<int>(g.numEdges());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * m, 2 * (n - 1));
  Eigen::VectorXd c(2 * m);
  for (int e = 0; e < m; ++e) {
    const Edge& edge = g.edges()[static_cast<std::size_t>(e)];
    const int i = static_cast<int>(edge.from.value), j = static_cast<int>(edge.to.value);
    const Eigen::Matrix2d u =
        Eigen::Matrix2d(edge.information.topLeftCorner<2, 2>()).llt().matrixU();
    const Eigen::Matrix2d rt = Pose2(0, 0, th[static_cast<std::size_t>(i)]).rotation().transpose();
    c.segment<2>(2 * e) = u * edge.measurement.translation();
    const Eigen::Vector2d t0 = g.nodes()[0].pose.translation();
    if (i > 0)
      a.block<2, 2>(2 * e, 2 * (i - 1)) -= u * rt;
    else
      c.segment<2>(2 * e) += u * rt * t0;
    if (j > 0)
      a.block<2, 2>(2 * e, 2 * (j - 1)) += u * rt;
    else
      c.segment<2>(2 * e) -= u * rt * t0;
  }
  const Eigen::VectorXd x = a.householderQr().solve(c);
  Eigen::MatrixXd t(n, 2);
  t.row(0) = g.nodes()[0].pose.translation().transpose();
  for (int i = 1; i < n; ++i) t.row(i) = x.segment<2>(2 * (i - 1)).transpose();
  return t;
}

double AngleDiff(double a, double b) { return std::remainder(a - b, kTwoPi); }

// Three laps of a square: the headings grow to 6 pi, so the loop closures between laps need
// their measurements shifted by whole turns, which LAGO finds along its spanning tree.
TEST(Lago, MatchesTheBestOfAllWrapAssignments) {
  std::mt19937 rng(5);
  PoseGraph g = testing::MakeSquareLaps(3, 4, &rng, 0.05);
  const std::size_t m = g.numEdges();
  // Odometry headings summed without wrapping: each closure's nearest whole-turn shift.
  std::vector<double> chain(g.numNodes(), g.nodes()[0].pose.theta());
  std::vector<double> k0(m, 0.0);
  std::vector<std::size_t> closures;
  for (std::size_t e = 0; e < m; ++e) {
    const Edge& edge = g.edges()[e];
    if (edge.kind == EdgeKind::kOdometry) {
      chain[edge.to.value] = chain[edge.from.value] + edge.measurement.theta();
    }
  }
  for (std::size_t e = 0; e < m; ++e) {
    const Edge& edge = g.edges()[e];
    if (edge.kind == EdgeKind::kOdometry) continue;
    closures.push_back(e);
    k0[e] = std::round((chain[edge.to.value] - chain[edge.from.value] - edge.measurement.theta()) /
                       kTwoPi);
  }
  ASSERT_EQ(closures.size(), 4u);
  // Brute force: k0 + {-2..2} on every closure, 5^4 dense solves.
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_th, th;
  for (int code = 0; code < 625; ++code) {
    std::vector<double> k = k0;
    for (std::size_t c = 0, rest = static_cast<std::size_t>(code); c < closures.size(); ++c) {
      k[closures[c]] += static_cast<double>(rest % 5) - 2.0;
      rest /= 5;
    }
    const double cost = DenseHeadings(g, k, th);
    if (cost < best) best = cost, best_th = th;
  }
  PoseGraph lago = g;
  for (Node& node : lago.nodes()) node.pose = Pose2();  // LAGO must not need a guess
  lago.nodes()[0].pose = g.nodes()[0].pose;
  const LagoSummary s = InitializeLago(lago);
  EXPECT_GT(s.wrapped_edges, 0);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_NEAR(AngleDiff(lago.nodes()[i].pose.theta(), best_th[i]), 0.0, 1e-9) << "node " << i;
  }
  const Eigen::MatrixXd t = DensePositions(g, best_th);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    const Eigen::Vector2d want = t.row(static_cast<Eigen::Index>(i)).transpose();
    EXPECT_LT((lago.nodes()[i].pose.translation() - want).norm(), 1e-8) << "node " << i;
  }
}

// Isotropic translation information takes LAGO's scalar path for the positions (x and y
// decoupled): the same answer as the dense solve at LAGO's headings.
TEST(Lago, IsotropicPositionsMatchTheDenseSolve) {
  std::mt19937 rng(12);
  PoseGraph g = testing::MakeSquareLaps(3, 4, &rng, 0.05);
  for (Edge& e : g.edges()) e.information = Eigen::Vector3d(80.0, 80.0, 400.0).asDiagonal();
  PoseGraph lago = g;
  InitializeLago(lago);
  std::vector<double> th;
  for (const Node& n : lago.nodes()) th.push_back(n.pose.theta());
  const Eigen::MatrixXd t = DensePositions(g, th);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    const Eigen::Vector2d want = t.row(static_cast<Eigen::Index>(i)).transpose();
    EXPECT_LT((lago.nodes()[i].pose.translation() - want).norm(), 1e-8) << "node " << i;
  }
}

// Exact measurements: LAGO's two linear steps give the ground truth itself (chi2 = 0).
TEST(Lago, ExactMeasurementsGiveTheTruth) {
  const PoseGraph truth = testing::MakeSquareLaps(2, 5, nullptr, 0.0);
  PoseGraph g = truth;
  std::mt19937 rng(3);
  testing::Perturb(g, rng, 5.0, 3.0);
  g.SetFixed(NodeId(7));
  g.nodes()[7].pose = truth.nodes()[7].pose;  // the root: a fixed node, not node 0
  InitializeLago(g);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_TRUE(g.nodes()[i].pose.isApprox(truth.nodes()[i].pose, 1e-9))
        << i << ": " << g.nodes()[i].pose << " vs " << truth.nodes()[i].pose;
  }
  EXPECT_LT(Chi2(g), 1e-15);
}

// From LAGO, Gauss-Newton reaches the optimum found from the ground truth.
TEST(Lago, GaussNewtonFromLagoReachesTheOptimumFromTruth) {
  std::mt19937 rng(8);
  const PoseGraph truth = testing::MakeSquareLaps(4, 6, &rng, 0.08);
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  PoseGraph from_truth = truth;
  const OptimizationSummary best = Optimize(from_truth, opt);
  PoseGraph g = truth;
  InitializeLago(g);
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(s.final_chi2, best.final_chi2, 1e-7 * best.final_chi2);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_TRUE(g.nodes()[i].pose.isApprox(from_truth.nodes()[i].pose, 1e-6)) << "node " << i;
  }
}

// Generated Manhattan worlds with 0.2 rad (11 degrees) of heading noise per edge: headings
// summed along the forest are off by more than pi a few dozen edges from the root, so wraps
// rounded from them leave a whole turn in some loops that no later rounding removes (GN then
// ends at chi2 998 and 991 against 734 and 722 on these two). The chordal relaxation's
// headings weigh every loop in; from them GN reaches the optimum found from the truth.
TEST(Lago, GaussNewtonFromLagoReachesTheOptimumOnNoisyManhattanWorlds) {
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  for (std::uint32_t seed = 1; seed <= 2; ++seed) {
    bench::ManhattanOptions o;
    o.poses = 1000;
    o.sigma_theta = 0.2;
    o.seed = seed;
    const bench::ManhattanGraph m = bench::MakeManhattanWorld(o);
    PoseGraph from_truth = m.graph;
    for (std::size_t i = 0; i < m.truth.size(); ++i) from_truth.nodes()[i].pose = m.truth[i];
    const OptimizationSummary best = Optimize(from_truth, opt);
    PoseGraph g = m.graph;
    InitializeLago(g);
    const OptimizationSummary s = Optimize(g, opt);
    EXPECT_TRUE(best.converged && s.converged) << "seed " << seed;
    EXPECT_NEAR(s.final_chi2, best.final_chi2, 1e-6 * best.final_chi2) << "seed " << seed;
  }
}

}  // namespace
}  // namespace slam2d
