// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <random>

#include "slam2d/backend/graph_check.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/spanning_tree.h"
#include "slam2d/core/error.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

class BothSolvers : public ::testing::TestWithParam<Solver> {};

// Exact measurements: the optimum is the ground truth with chi2 = 0.
TEST_P(BothSolvers, ConsistentLoopReachesGroundTruth) {
  std::mt19937 rng(11);
  PoseGraph g = testing::MakeLoop(40, 10.0);
  const PoseGraph truth = g;
  testing::Perturb(g, rng, 0.3, 0.05);
  g.nodes()[0].pose = truth.nodes()[0].pose;  // the gauge
  OptimizerOptions opt;
  opt.solver = GetParam();
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged) << ToString(s.stop_reason);
  EXPECT_LT(s.final_chi2, 1e-16);
  EXPECT_GT(s.initial_chi2, 1.0);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_TRUE(g.nodes()[i].pose.isApprox(truth.nodes()[i].pose, 1e-8))
        << i << ": " << g.nodes()[i].pose << " vs " << truth.nodes()[i].pose;
  }
}

// Two contradicting measurements of the same motion: the optimum is their information-weighted
// mean, chi2_min = w1 w2 / (w1 + w2) * (z1 - z2)^2 per component.
TEST_P(BothSolvers, ParallelEdgesGiveWeightedMean) {
  PoseGraph g;
  g.AddNode(NodeId(0), Pose2());
  g.AddNode(NodeId(1), Pose2(0.2, -0.1, 0.05));
  g.AddEdge({NodeId(0), NodeId(1), Pose2(1.0, 2.0, 0.1), 4.0 * Eigen::Matrix3d::Identity()});
  g.AddEdge({NodeId(0), NodeId(1), Pose2(2.0, 1.0, 0.3), 1.0 * Eigen::Matrix3d::Identity()});
  OptimizerOptions opt;
  opt.solver = GetParam();
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged);
  // The first node is the gauge; the relative pose Z = X0^-1 X1 is then X1 itself. The error
  // is not linear in X1 (it rotates with Z^-1), so compare chi2 against a fine grid search
  // instead of the linear formula, and check the linear formula for theta (exactly linear).
  const Pose2 x1 = g.node(NodeId(1)).pose;
  EXPECT_NEAR(x1.theta(), (4.0 * 0.1 + 1.0 * 0.3) / 5.0, 1e-9);
  EXPECT_NEAR(s.final_chi2, Chi2(g), 1e-12);
  double best = 1e300;
  for (int ix = -50; ix <= 50; ++ix) {
    for (int iy = -50; iy <= 50; ++iy) {
      PoseGraph probe = g;
      probe.node(NodeId(1)).pose = Pose2(x1.x() + ix * 1e-3, x1.y() + iy * 1e-3, x1.theta());
      best = std::min(best, Chi2(probe));
    }
  }
  EXPECT_LE(s.final_chi2, best + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Optimizer, BothSolvers,
                         ::testing::Values(Solver::kGaussNewton, Solver::kLevenbergMarquardt));

TEST(Optimizer, NoisyLoopNeedsSeveralIterationsAndDecreasesChi2) {
  std::mt19937 rng(5);
  PoseGraph g = testing::MakeLoop(60, 15.0, &rng, 0.05);
  testing::Perturb(g, rng, 0.5, 0.1);
  std::vector<double> chi2;
  OptimizerOptions opt;
  opt.callback = [&](const IterationStats& st) { chi2.push_back(st.chi2); };
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged);
  EXPECT_GE(s.iterations, 2);
  EXPECT_EQ(chi2.size(), static_cast<std::size_t>(s.iterations));
  for (std::size_t k = 1; k < chi2.size(); ++k) EXPECT_LE(chi2[k], chi2[k - 1] * (1 + 1e-12));
  EXPECT_LT(s.final_chi2, s.initial_chi2);
  // At the optimum the gradient vanishes: a second run changes nothing.
  const double first = s.final_chi2;
  const OptimizationSummary again = Optimize(g, opt);
  EXPECT_NEAR(again.final_chi2, first, 1e-9 * first);
  EXPECT_LE(again.iterations, 2);
}

TEST(Optimizer, DcsRejectsAWrongLoopClosure) {
  std::mt19937 rng(9);
  PoseGraph g = testing::MakeLoop(50, 10.0, &rng, 0.01);
  const PoseGraph truth = testing::MakeLoop(50, 10.0);
  // A wrong loop closure claiming node 12 sits 3 m beside node 37.
  Edge bad{NodeId(12), NodeId(37), Pose2(3.0, 0.0, 0.0), Eigen::Matrix3d::Identity() * 100.0,
           EdgeKind::kLoopClosure};
  g.AddEdge(bad);
  auto max_error = [&](const PoseGraph& est) {
    double worst = 0.0;
    for (std::size_t i = 0; i < est.numNodes(); ++i) {
      worst = std::max(worst, (est.nodes()[i].pose.translation() -
                               truth.nodes()[i].pose.translation()).norm());
    }
    return worst;
  };
  PoseGraph plain = g, robust = g;
  Optimize(plain);
  OptimizerOptions opt;
  opt.SetKernel(EdgeKind::kLoopClosure, {RobustKernelType::kDcs, 1.0});
  Optimize(robust, opt);
  EXPECT_GT(max_error(plain), 0.5);
  EXPECT_LT(max_error(robust), 0.1);
}

TEST(Optimizer, RejectsBadGraphsWithClearErrors) {
  auto expect_error = [](PoseGraph g, const std::string& fragment) {
    try {
      Optimize(g);
      ADD_FAILURE() << "no error, expected: " << fragment;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const PoseGraph good = testing::MakeLoop(6, 2.0);
  {
    PoseGraph g = good;  // an edge to a missing node, pushed past AddEdge's check
    g.edges().push_back({NodeId(0), NodeId(99), Pose2(), Eigen::Matrix3d::Identity()});
    expect_error(g, "missing");
  }
  {
    PoseGraph g = good;
    g.edges()[1].measurement = Pose2(std::nan(""), 0.0, 0.0);
    expect_error(g, "not finite");
  }
  {
    PoseGraph g = good;
    g.edges()[2].information(1, 1) = -1.0;
    expect_error(g, "positive definite");
  }
  {
    PoseGraph g = good;
    g.edges()[2].information(0, 1) = 0.5;  // asymmetric
    expect_error(g, "symmetric");
  }
  {
    PoseGraph g = good;
    g.AddEdge({NodeId(3), NodeId(3), Pose2(), Eigen::Matrix3d::Identity()});
    expect_error(g, "itself");
  }
  {
    PoseGraph g = good;
    g.nodes()[4].pose = Pose2(0.0, std::numeric_limits<double>::infinity(), 0.0);
    expect_error(g, "node 4");
  }
}

// Behaviour chosen for disconnected graphs: an error naming the component, or (on request)
// each component anchored at its first node.
TEST(Optimizer, DisconnectedGraph) {
  PoseGraph g = testing::MakeLoop(6, 2.0);
  g.AddNode(NodeId(50), Pose2(1, 1, 0));
  g.AddNode(NodeId(51), Pose2(3, 1, 0));
  g.AddEdge({NodeId(50), NodeId(51), Pose2(1, 0, 0), Eigen::Matrix3d::Identity()});
  try {
    PoseGraph copy = g;
    Optimize(copy);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("disconnected"), std::string::npos) << what;
    EXPECT_NE(what.find("node 50"), std::string::npos) << what;
  }
  OptimizerOptions opt;
  opt.anchor_components = true;
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_TRUE(s.converged);
  EXPECT_TRUE(g.node(NodeId(50)).pose.isApprox(Pose2(1, 1, 0)));  // the anchor stays
  EXPECT_TRUE(g.node(NodeId(51)).pose.isApprox(Pose2(2, 1, 0), 1e-9));
  // A fixed node in the second component is enough too.
  PoseGraph h = g;
  h.SetFixed(NodeId(0));
  h.SetFixed(NodeId(51));
  EXPECT_NO_THROW(Optimize(h));
  EXPECT_EQ(ChooseFixedNodes(h, false)[h.IndexOf(NodeId(50))], false);
}

TEST(Optimizer, FixedNodesStayPut) {
  std::mt19937 rng(1);
  PoseGraph g = testing::MakeLoop(20, 5.0, &rng, 0.1);
  testing::Perturb(g, rng, 0.2, 0.05);
  g.SetFixed(NodeId(4));
  g.SetFixed(NodeId(13));
  const Pose2 a = g.node(NodeId(4)).pose, b = g.node(NodeId(13)).pose;
  Optimize(g);
  EXPECT_TRUE(g.node(NodeId(4)).pose.isApprox(a, 0.0));
  EXPECT_TRUE(g.node(NodeId(13)).pose.isApprox(b, 0.0));
}

TEST(SpanningTree, ExactMeasurementsGiveTheTruth) {
  PoseGraph g = testing::MakeLoop(30, 8.0);
  const PoseGraph truth = g;
  for (std::size_t i = 1; i < g.numNodes(); ++i) g.nodes()[i].pose = Pose2();
  InitializeSpanningTree(g);
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_TRUE(g.nodes()[i].pose.isApprox(truth.nodes()[i].pose, 1e-9)) << i;
  }
  EXPECT_LT(Chi2(g), 1e-15);
}

TEST(SpanningTree, ChainsFromTheFixedNodeAndBackwardsAlongEdges) {
  PoseGraph g;
  for (int k = 0; k < 4; ++k) g.AddNode(NodeId(k), Pose2());
  g.AddEdge({NodeId(1), NodeId(0), Pose2(1, 0, 0), Eigen::Matrix3d::Identity()});
  g.AddEdge({NodeId(1), NodeId(2), Pose2(0, 1, 1.5707963267948966), Eigen::Matrix3d::Identity()});
  g.AddEdge({NodeId(2), NodeId(3), Pose2(2, 0, 0), Eigen::Matrix3d::Identity()});
  g.nodes()[2].pose = Pose2(5, 5, 0);
  g.SetFixed(NodeId(2));
  InitializeSpanningTree(g);
  EXPECT_TRUE(g.node(NodeId(2)).pose.isApprox(Pose2(5, 5, 0)));
  EXPECT_TRUE(g.node(NodeId(3)).pose.isApprox(Pose2(7, 5, 0), 1e-12));
  // X1 = X2 Z12^-1; X0 = X1 Z10.
  const Pose2 x1 = Pose2(5, 5, 0) * Pose2(0, 1, 1.5707963267948966).inverse();
  EXPECT_TRUE(g.node(NodeId(1)).pose.isApprox(x1, 1e-12));
  EXPECT_TRUE(g.node(NodeId(0)).pose.isApprox(x1 * Pose2(1, 0, 0), 1e-12));
}

}  // namespace
}  // namespace slam2d
