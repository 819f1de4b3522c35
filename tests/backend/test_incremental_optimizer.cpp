// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "slam2d/backend/incremental_optimizer.h"
#include "slam2d/backend/normal_equations.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

TEST(IncrementalOptimizer, ReusesTheAnalysisUntilTheStructureChanges) {
  std::mt19937 rng(2);
  const PoseGraph full = testing::MakeLoop(30, 6.0, &rng, 0.05);
  IncrementalOptimizer inc;
  for (std::size_t i = 0; i < 20; ++i) inc.AddNode(full.nodes()[i].id, full.nodes()[i].pose);
  for (const Edge& e : full.edges()) {
    if (e.from.value < 20 && e.to.value < 20) inc.AddEdge(e);
  }
  const OptimizationSummary a = inc.Optimize();
  EXPECT_EQ(inc.symbolic_analyses(), 1);
  EXPECT_FALSE(a.reused_analysis);
  inc.SetPose(NodeId(7), Pose2(0, 0, 0));  // values only
  const OptimizationSummary b = inc.Optimize();
  EXPECT_EQ(inc.symbolic_analyses(), 1);
  EXPECT_TRUE(b.reused_analysis);
  EXPECT_NEAR(a.final_chi2, b.final_chi2, 1e-6 * a.final_chi2 + 1e-12);
  for (std::size_t i = 20; i < 30; ++i) inc.AddNode(full.nodes()[i].id, full.nodes()[i].pose);
  for (const Edge& e : full.edges()) {
    if (e.from.value >= 20 || e.to.value >= 20) inc.AddEdge(e);
  }
  const OptimizationSummary c = inc.Optimize();
  EXPECT_EQ(inc.symbolic_analyses(), 2);
  EXPECT_FALSE(c.reused_analysis);
  // Same answer as a one-shot optimisation of the whole graph.
  PoseGraph oneshot = full;
  Optimize(oneshot);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_TRUE(inc.pose(NodeId(i)).isApprox(oneshot.nodes()[i].pose, 1e-7)) << i;
  }
}

// The normal equations at the graph's poses with node 0 holding the gauge, as the optimiser's.
NormalEquations NodeZeroFixed(const PoseGraph& g) {
  std::vector<bool> fixed(g.numNodes(), false);
  fixed[0] = true;
  NormalEquations eq(g, fixed);
  eq.Fill(g, KernelSet{});
  return eq;
}

TEST(IncrementalOptimizer, MarginalCovarianceMatchesDenseInverse) {
  std::mt19937 rng(4);
  PoseGraph g = testing::MakeLoop(25, 5.0, &rng, 0.05);
  g.edges()[3].information << 80, 5, 2, 5, 60, 1, 2, 1, 500;
  IncrementalOptimizer inc(g);
  inc.Optimize();
  const NormalEquations eq = NodeZeroFixed(inc.graph());
  const Eigen::MatrixXd cov = eq.DenseH().inverse();
  for (int id : {1, 7, 12, 24}) {
    const Eigen::Matrix3d m = inc.MarginalCovariance(NodeId(id));
    const int o = eq.OffsetOf(static_cast<std::size_t>(id));
    const Eigen::Matrix3d expected = cov.block<3, 3>(o, o);
    EXPECT_LT((m - expected).norm(), 1e-9 * expected.norm()) << id << "\n" << m << "\n" << expected;
  }
  EXPECT_TRUE(inc.MarginalCovariance(NodeId(0)).isZero());
  // Uncertainty grows away from the fixed node: node 12 (opposite side) > node 1.
  EXPECT_GT(inc.MarginalCovariance(NodeId(12)).trace(), inc.MarginalCovariance(NodeId(1)).trace());
}

TEST(IncrementalOptimizer, AllMarginalsAndCrossCovariancesMatchDenseInverse) {
  std::mt19937 rng(6);
  PoseGraph g = testing::MakeLoop(40, 6.0, &rng, 0.05);
  g.AddEdge({NodeId(5), NodeId(25), g.node(NodeId(5)).pose.between(g.node(NodeId(25)).pose),
             Eigen::Matrix3d::Identity() * 50.0});  // a chord: fill in the factor
  for (FactorMethod method : {FactorMethod::kBlock, FactorMethod::kSimplicial}) {
    OptimizerOptions o;
    o.factor_method = method;
    IncrementalOptimizer inc(g, o);
    inc.Optimize();
    const NormalEquations eq = NodeZeroFixed(inc.graph());
    const Eigen::MatrixXd cov = eq.DenseH().inverse();
    const MarginalCovariances c = inc.Covariances(NodeId(17));
    ASSERT_EQ(c.diagonal.size(), g.numNodes());
    const int oi = eq.OffsetOf(17);
    EXPECT_TRUE(c.diagonal[0].isZero());
    EXPECT_TRUE(c.with_node[0].isZero());
    for (std::size_t k = 1; k < g.numNodes(); ++k) {
      const int ok = eq.OffsetOf(k);
      const Eigen::Matrix3d diag = cov.block<3, 3>(ok, ok), cross = cov.block<3, 3>(ok, oi);
      EXPECT_LT((c.diagonal[k] - diag).norm(), 1e-9 * diag.norm()) << k;
      EXPECT_LT((c.with_node[k] - cross).norm(), 1e-9 * cov.norm()) << k;
    }
    EXPECT_LT((c.diagonal[17] - inc.MarginalCovariance(NodeId(17))).norm(),
              1e-9 * c.diagonal[17].norm());
  }
}

// A chain along x with unit information from a fixed origin: the x variance of node k is k.
TEST(IncrementalOptimizer, MarginalOfAChainIsAnalytic) {
  IncrementalOptimizer inc;
  inc.AddNode(NodeId(0), Pose2());
  for (int k = 1; k <= 10; ++k) {
    inc.AddNode(NodeId(k), Pose2(k, 0, 0));
    inc.AddEdge({NodeId(k - 1), NodeId(k), Pose2(1, 0, 0), Eigen::Matrix3d::Identity()});
  }
  inc.Optimize();
  for (int k = 1; k <= 10; ++k) {
    const Eigen::Matrix3d m = inc.MarginalCovariance(NodeId(k));
    EXPECT_NEAR(m(0, 0), k, 1e-9);
    EXPECT_NEAR(m(2, 2), k, 1e-9);
    // y: sum over the chain of unit translation noise plus heading noise lever arms:
    // var(y_k) = k + sum_{j=1}^{k-1} (k - j)^2.
    double var_y = k;
    for (int j = 1; j < k; ++j) var_y += (k - j) * (k - j);
    EXPECT_NEAR(m(1, 1), var_y, 1e-8);
  }
}

}  // namespace
}  // namespace slam2d
