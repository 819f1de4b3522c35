// SPDX-License-Identifier: MIT
// The automatic choice of the initial guess: the lower-chi2 of the given poses and LAGO's.
#include <gtest/gtest.h>

#include <random>

#include "slam2d/backend/initial_guess.h"
#include "slam2d/backend/lago.h"
#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/spanning_tree.h"
#include "slam2d/core/error.h"
#include "test_helpers.h"

namespace slam2d {
namespace {

PoseGraph Optimum(PoseGraph g) {
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  Optimize(g, opt);
  return g;
}

// Poses composed along the odometry edges alone (as a robot's dead reckoning).
void ComposeOdometry(PoseGraph& g) {
  for (const Edge& e : g.edges()) {
    if (e.kind == EdgeKind::kOdometry) g.node(e.to).pose = g.node(e.from).pose * e.measurement;
  }
}

TEST(InitialGuess, AutoKeepsAGuessBetterThanLago) {
  std::mt19937 rng(21);
  const PoseGraph optimum = Optimum(testing::MakeSquareLaps(4, 6, &rng, 0.08));
  PoseGraph g = optimum;
  const InitialGuessChoice c = InitializeGuess(g, InitialGuess::kAuto, true);
  EXPECT_EQ(c.used, InitialGuess::kGiven);
  PoseGraph lago = optimum;
  InitializeLago(lago);
  EXPECT_DOUBLE_EQ(c.lago_chi2, Chi2(lago));
  EXPECT_DOUBLE_EQ(c.given_chi2, Chi2(optimum));
  EXPECT_LT(c.given_chi2, c.lago_chi2);  // LAGO is an approximation, the optimum is not
  for (std::size_t i = 0; i < g.numNodes(); ++i) {
    EXPECT_TRUE(g.nodes()[i].pose.isApprox(optimum.nodes()[i].pose, 0.0)) << "node " << i;
  }
}

// Dead reckoning with heading noise over four laps: the loop closures' errors are large, LAGO
// is chosen, and Gauss-Newton from it reaches the optimum found from the ground truth.
TEST(InitialGuess, AutoChoosesLagoOverDeadReckoning) {
  std::mt19937 rng(4);
  const PoseGraph truth = testing::MakeSquareLaps(4, 6, &rng, 0.08);
  const PoseGraph optimum = Optimum(truth);
  PoseGraph g = truth;
  ComposeOdometry(g);
  const double dead_reckoning_chi2 = Chi2(g);
  const InitialGuessChoice c = InitializeGuess(g, InitialGuess::kAuto, true);
  EXPECT_EQ(c.used, InitialGuess::kLago);
  EXPECT_DOUBLE_EQ(c.given_chi2, dead_reckoning_chi2);
  EXPECT_DOUBLE_EQ(c.lago_chi2, Chi2(g));
  EXPECT_LT(c.lago_chi2, c.given_chi2);
  EXPECT_GT(c.lago.wrapped_edges, 0);
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  const OptimizationSummary s = Optimize(g, opt);
  EXPECT_NEAR(s.final_chi2, Chi2(optimum), 1e-7 * Chi2(optimum));
}

// A guess with a lower chi2 than LAGO's but a gross heading residual: an extra closure whose
// heading measurement is 3 rad off, with so little heading information that it barely adds to
// chi2. The rule calls the guess poor all the same.
TEST(InitialGuess, AutoCallsAGuessWithAGrossHeadingResidualPoor) {
  std::mt19937 rng(21);
  PoseGraph g = Optimum(testing::MakeSquareLaps(4, 6, &rng, 0.08));
  Edge odd{NodeId(3), NodeId(40), g.node(NodeId(3)).pose.between(g.node(NodeId(40)).pose),
           Eigen::Matrix3d::Identity(), EdgeKind::kLoopClosure};
  odd.measurement = odd.measurement * Pose2(0.0, 0.0, 3.0);
  odd.information.diagonal() << 1e-6, 1e-6, 1e-8;
  g.AddEdge(odd);
  const double chi2 = Chi2(g);
  const double residual = MaxHeadingResidual(g);
  EXPECT_NEAR(residual, 3.0, 1e-9);
  const InitialGuessChoice c = InitializeGuess(g, InitialGuess::kAuto, true);
  EXPECT_DOUBLE_EQ(c.given_chi2, chi2);
  EXPECT_DOUBLE_EQ(c.given_max_heading_residual, residual);
  EXPECT_LT(c.given_chi2, c.lago_chi2);
  EXPECT_EQ(c.used, InitialGuess::kLago);
}

TEST(InitialGuess, WithoutPosesAutoComparesTheSpanningTreeAndGivenIsAnError) {
  std::mt19937 rng(9);
  PoseGraph g = testing::MakeSquareLaps(3, 5, &rng, 0.05);
  PoseGraph tree = g;
  InitializeSpanningTree(tree);
  PoseGraph lago = g;
  InitializeLago(lago);
  const InitialGuessChoice c = InitializeGuess(g, InitialGuess::kAuto, false);
  EXPECT_DOUBLE_EQ(c.given_chi2, Chi2(tree));
  EXPECT_DOUBLE_EQ(c.lago_chi2, Chi2(lago));
  const bool poor = Chi2(lago) < Chi2(tree) || MaxHeadingResidual(tree) > kPoorHeadingResidual;
  EXPECT_EQ(c.used, poor ? InitialGuess::kLago : InitialGuess::kSpanningTree);
  EXPECT_THROW(InitializeGuess(g, InitialGuess::kGiven, false), Error);
}

TEST(InitialGuess, NamesRoundTrip) {
  for (InitialGuess g : {InitialGuess::kAuto, InitialGuess::kGiven, InitialGuess::kSpanningTree,
                         InitialGuess::kLago}) {
    EXPECT_EQ(ParseInitialGuess(ToString(g)), g);
  }
  EXPECT_THROW(ParseInitialGuess("odometry"), Error);
}

}  // namespace
}  // namespace slam2d
