// SPDX-License-Identifier: MIT
// The optimiser on the public 2-D pose-graph datasets against the reference chi2 of
// ../shared/data/README.md (g2o's Gauss-Newton from a spanning tree), and against ground truth.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

#include "shared_data.h"
#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/spanning_tree.h"
#include "slam2d/core/graph_io.h"

namespace slam2d {
namespace {

struct Case {
  const char* file;
  double reference_chi2;
  bool spanning_tree;  // start from a spanning tree instead of the file's vertices
  Solver solver;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class PoseGraphDataset : public ::testing::TestWithParam<Case> {};

TEST_P(PoseGraphDataset, ConvergesToReferenceChi2) {
  const Case& c = GetParam();
  const auto path = testing::SharedData(std::string("posegraphs/") + c.file);
  SLAM2D_REQUIRE_SHARED_FILE(path);
  GraphReadResult read = ReadGraph(path.string());
  if (c.spanning_tree || !read.has_vertices) InitializeSpanningTree(read.graph);
  OptimizerOptions opt;
  opt.solver = c.solver;
  PoseGraph with_reuse = read.graph;
  const OptimizationSummary s = Optimize(read.graph, opt);
  std::cout << "[ dataset  ] " << c.file << ": chi2 " << s.initial_chi2 << " -> "
            << s.final_chi2 << " (reference " << c.reference_chi2 << ") in " << s.iterations
            << " iterations, " << s.total_s * 1e3 << " ms, " << ToString(s.stop_reason) << "\n";
  EXPECT_TRUE(s.converged) << ToString(s.stop_reason);
  EXPECT_LE(s.final_chi2, c.reference_chi2 * (1.0 + 1e-6));
  EXPECT_NEAR(s.final_chi2, Chi2(read.graph), 1e-9 * s.final_chi2);

  // Reusing a factorisation as a PCG preconditioner (by default only for factorisations of
  // 1e9 multiply-adds and more, beyond these graphs) changes the cost, not the optimum.
  EXPECT_EQ(s.factorizations, s.iterations);
  opt.reuse_factor_min_flops = 0.0;
  const OptimizationSummary reused = Optimize(with_reuse, opt);
  EXPECT_LE(reused.factorizations, s.factorizations);
  EXPECT_NEAR(reused.final_chi2, s.final_chi2, 1e-8 * s.final_chi2);
}

INSTANTIATE_TEST_SUITE_P(
    Reference, PoseGraphDataset,
    ::testing::Values(
        Case{"g2o/intel.g2o", 546.461112, false, Solver::kGaussNewton},
        Case{"g2o/intel.g2o", 546.461112, false, Solver::kLevenbergMarquardt},
        Case{"carlone/input_INTEL_g2o.g2o", 215.831117, true, Solver::kGaussNewton},
        Case{"carlone/INTEL_P_toro.graph", 212.697318, false, Solver::kGaussNewton},
        Case{"sesync/intel.g2o", 45.004696, false, Solver::kGaussNewton},
        Case{"sesync/intel.g2o", 45.004696, false, Solver::kLevenbergMarquardt},
        Case{"carlone/input_M3500_g2o.g2o", 137.912951, false, Solver::kGaussNewton},
        Case{"carlone/input_M3500_g2o.g2o", 137.912951, false, Solver::kLevenbergMarquardt},
        Case{"g2o/manhattanOlson3500.g2o", 146.076613, false, Solver::kGaussNewton},
        Case{"vertigo/manhattanOlson3500_Olson.g2o", 146.076745, false, Solver::kGaussNewton},
        Case{"sesync/manhattan.g2o", 3549.036566, true, Solver::kGaussNewton},
        Case{"sesync/city10000.g2o", 511.985164, false, Solver::kGaussNewton},
        Case{"sesync/ais2klinik.g2o.gz", 172.815579, false, Solver::kGaussNewton},
        Case{"sesync/kitti_05.g2o", 157.104365, true, Solver::kGaussNewton},
        Case{"vertigo/ring.g2o", 11.163101, false, Solver::kGaussNewton},
        Case{"vertigo/ringCity.g2o", 262.817533, false, Solver::kGaussNewton},
        Case{"vertigo/ringCity.g2o", 262.817533, false, Solver::kLevenbergMarquardt},
        Case{"vertigo/ringCity.g2o", 262.817533, true, Solver::kLevenbergMarquardt}));

// Translation RMSE (m) against ground truth after the least-squares rigid alignment of the
// positions (2-D Kabsch / Horn), so a small heading error at node 0 does not dominate.
double RmseToTruth(const PoseGraph& est, const PoseGraph& truth) {
  const double n = static_cast<double>(est.numNodes());
  Eigen::Vector2d me = Eigen::Vector2d::Zero(), mt = Eigen::Vector2d::Zero();
  for (const Node& node : est.nodes()) {
    me += node.pose.translation() / n;
    mt += truth.node(node.id).pose.translation() / n;
  }
  double sxx = 0.0, sxy = 0.0;  // sum of dot and cross products of the centred positions
  for (const Node& node : est.nodes()) {
    const Eigen::Vector2d a = node.pose.translation() - me;
    const Eigen::Vector2d b = truth.node(node.id).pose.translation() - mt;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double angle = std::atan2(sxy, sxx);
  const Eigen::Matrix2d r = Pose2(0, 0, angle).rotation();
  double sum = 0.0;
  for (const Node& node : est.nodes()) {
    const Eigen::Vector2d p = r * (node.pose.translation() - me) + mt;
    sum += (p - truth.node(node.id).pose.translation()).squaredNorm();
  }
  return std::sqrt(sum / n);
}

struct TruthCase {
  const char* file;
  const char* truth;
  double max_rmse;  // m, after optimisation
};

void PrintTo(const TruthCase& c, std::ostream* os) { *os << c.file; }

class GroundTruth : public ::testing::TestWithParam<TruthCase> {};

TEST_P(GroundTruth, OptimumIsCloserToTruthThanTheGuess) {
  const TruthCase& c = GetParam();
  const auto path = testing::SharedData(std::string("posegraphs/") + c.file);
  const auto truth_path = testing::SharedData(std::string("posegraphs/") + c.truth);
  SLAM2D_REQUIRE_SHARED_FILE(path);
  SLAM2D_REQUIRE_SHARED_FILE(truth_path);
  GraphReadResult read = ReadGraph(path.string());
  GraphReadResult truth = ReadGraph(truth_path.string());
  if (!truth.has_vertices) InitializeSpanningTree(truth.graph);  // iSAM: chain the truth
  if (!read.has_vertices) InitializeSpanningTree(read.graph);
  const double before = RmseToTruth(read.graph, truth.graph);
  OptimizerOptions opt;
  opt.solver = Solver::kGaussNewton;
  const OptimizationSummary s = Optimize(read.graph, opt);
  const double after = RmseToTruth(read.graph, truth.graph);
  std::cout << "[ truth    ] " << c.file << ": chi2 " << s.final_chi2 << ", translation RMSE "
            << before << " m (initial guess) -> " << after << " m\n";
  EXPECT_TRUE(s.converged);
  EXPECT_LT(after, before);
  EXPECT_LT(after, c.max_rmse);
}

INSTANTIATE_TEST_SUITE_P(
    Datasets, GroundTruth,
    ::testing::Values(TruthCase{"vertigo/ring.g2o", "vertigo/ring_groundTruth.g2o", 2.0},
                      TruthCase{"vertigo/ringCity.g2o", "vertigo/ringCity_groundTruth.g2o", 2.0},
                      TruthCase{"isam/manhattanOlson3500.txt",
                                "isam/manhattanOlson3500_groundtruth.txt", 2.0},
                      TruthCase{"isam/city10000.txt", "isam/city10000_groundtruth.txt", 2.0}));

}  // namespace
}  // namespace slam2d
