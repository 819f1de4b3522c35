// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/se2_error.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

// The 1-D example of the seed lecture (graph-based SLAM with pose graphs): a prior x0 = -3,
// x1 = x0 + 5, x2 = x1 + 3, unit information. Modelled in SE(2) along x: a fixed origin node
// carries the prior as an edge origin -> x0 of -3. Linearised at x = 0, the x-unknowns give the
// lecture's information matrix [[2,-1,0],[-1,2,-1],[0,-1,1]] and information vector
// xi = -b = [-8, 2, 3]; the solution is [-3, 2, 5].
PoseGraph LectureGraph() {
  PoseGraph g;
  g.AddNode(NodeId(100), Pose2());
  for (int k = 0; k < 3; ++k) g.AddNode(NodeId(k), Pose2());
  g.SetFixed(NodeId(100));
  g.AddEdge({NodeId(100), NodeId(0), Pose2(-3, 0, 0), Eigen::Matrix3d::Identity()});
  g.AddEdge({NodeId(0), NodeId(1), Pose2(5, 0, 0), Eigen::Matrix3d::Identity()});
  g.AddEdge({NodeId(1), NodeId(2), Pose2(3, 0, 0), Eigen::Matrix3d::Identity()});
  return g;
}

TEST(NormalEquations, LectureOneDimensionalExample) {
  PoseGraph g = LectureGraph();
  NormalEquations eq(g, {true, false, false, false});
  ASSERT_EQ(eq.dimension(), 9);
  eq.Fill(g, KernelSet{});
  const Eigen::MatrixXd h = eq.DenseH();
  Eigen::Matrix3d hx;
  Eigen::Vector3d xi;
  for (int r = 0; r < 3; ++r) {
    xi[r] = -eq.b()[3 * r];
    for (int c = 0; c < 3; ++c) hx(r, c) = h(3 * r, 3 * c);
  }
  Eigen::Matrix3d expected_h;
  expected_h << 2, -1, 0, -1, 2, -1, 0, -1, 1;
  EXPECT_TRUE(hx.isApprox(expected_h, 1e-12)) << hx;
  EXPECT_TRUE(xi.isApprox(Eigen::Vector3d(-8, 2, 3), 1e-12)) << xi.transpose();
  const Eigen::Vector3d solution = hx.ldlt().solve(xi);
  EXPECT_TRUE(solution.isApprox(Eigen::Vector3d(-3, 2, 5), 1e-12));

  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged);
  EXPECT_NEAR(g.node(NodeId(0)).pose.x(), -3.0, 1e-9);
  EXPECT_NEAR(g.node(NodeId(1)).pose.x(), 2.0, 1e-9);
  EXPECT_NEAR(g.node(NodeId(2)).pose.x(), 5.0, 1e-9);
  EXPECT_NEAR(s.final_chi2, 0.0, 1e-12);
  EXPECT_NEAR(s.initial_chi2, 9 + 25 + 9, 1e-12);
}

// H and b against J^T W Omega J and J^T W Omega e with J from numeric differentiation of the
// stacked error vector of a random graph (with a fixed node and a robust kernel).
TEST(NormalEquations, MatchesBruteForceFromNumericJacobian) {
  std::mt19937 rng(3);
  PoseGraph g = testing::MakeLoop(7, 4.0, &rng, 0.2);
  testing::Perturb(g, rng, 0.3, 0.1);
  g.edges()[2].information << 50, 3, 1, 3, 40, 2, 1, 2, 300;  // off-diagonal information
  g.SetFixed(NodeId(3));
  KernelSet kernels{};
  kernels[static_cast<int>(EdgeKind::kLoopClosure)] = {RobustKernelType::kCauchy, 2.0};
  std::vector<bool> fixed(g.numNodes(), false);
  fixed[3] = true;
  NormalEquations eq(g, fixed);
  const NormalEquations::FillStats stats = eq.Fill(g, kernels);

  const int m = 3 * static_cast<int>(g.numEdges());
  const int n = eq.dimension();
  auto errors = [&](const PoseGraph& graph) {
    Eigen::VectorXd e(m);
    for (std::size_t k = 0; k < graph.numEdges(); ++k) {
      const Edge& edge = graph.edges()[k];
      e.segment<3>(3 * k) =
          EdgeError(graph.node(edge.from).pose, graph.node(edge.to).pose, edge.measurement);
    }
    return e;
  };
  const Eigen::VectorXd e0 = errors(g);
  Eigen::MatrixXd J(m, n);
  const double step = 1e-6;
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    const int o = eq.OffsetOf(i);
    if (o < 0) continue;
    for (int d = 0; d < 3; ++d) {
      PoseGraph plus = g, minus = g;
      Eigen::Vector3d vp = g.nodes()[i].pose.vector(), vm = vp;
      vp[d] += step;
      vm[d] -= step;
      plus.nodes()[i].pose = Pose2::FromVector(vp);
      minus.nodes()[i].pose = Pose2::FromVector(vm);
      Eigen::VectorXd diff = errors(plus) - errors(minus);
      for (int r = 2; r < m; r += 3) diff[r] = NormalizeAngle(diff[r]);
      J.col(o + d) = diff / (2 * step);
    }
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(m, m);
  double chi2 = 0.0;
  for (std::size_t k = 0; k < g.numEdges(); ++k) {
    const Edge& edge = g.edges()[k];
    const double s = e0.segment<3>(3 * k).dot(edge.information * e0.segment<3>(3 * k));
    chi2 += s;
    W.block<3, 3>(3 * k, 3 * k) =
        EvaluateKernel(kernels[static_cast<int>(edge.kind)], s).weight * edge.information;
  }
  const Eigen::MatrixXd h = J.transpose() * W * J;
  const Eigen::VectorXd b = J.transpose() * W * e0;
  EXPECT_NEAR(stats.chi2, chi2, 1e-9 * chi2);
  EXPECT_LT((eq.DenseH() - h).norm(), 1e-5 * h.norm());
  EXPECT_LT((eq.b() - b).norm(), 1e-5 * b.norm());
  EXPECT_NEAR(Chi2(g), chi2, 1e-9 * chi2);
}

}  // namespace
}  // namespace slam2d
