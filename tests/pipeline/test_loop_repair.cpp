// SPDX-License-Identifier: MIT
// Loops the online pass missed, closed from the map's check of itself (loop_closure.repair),
// against the shipped building's exact ground truth.
#include <gtest/gtest.h>

#include <iostream>

#include "pipeline_test_util.h"
#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/eval/loop_closure_quality.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d {
namespace {

struct Outcome {
  AteResult ate;
  LoopClosureQuality closures;
  MapConsistency check;
  PipelineStats stats;
};

class LoopRepairOnBuilding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto dir = testing::SourcePath("data/building");
    CarmenReader reader((dir / "log.clf.gz").string());
    while (auto record = reader.Next()) {
      if (auto* scan = std::get_if<LaserScan>(&*record)) scans_.push_back(*scan);
    }
    ground_truth_ = ReadTum((dir / "groundtruth.tum").string());
  }

  static Outcome RunWith(const PipelineConfig& config) {
    SlamPipeline pipeline(config);
    for (const LaserScan& s : scans_) pipeline.AddScan(s);
    pipeline.Finish();
    return {ComputeAte(pipeline.trajectory(), ground_truth_),
            EvaluateLoopClosures(pipeline.graph(), ground_truth_), pipeline.map_consistency(),
            pipeline.stats()};
  }

  static inline std::vector<LaserScan> scans_;
  static inline Trajectory ground_truth_;
};

/// No candidate verified online (max_candidates 0, which also leaves the ICP refinement
/// nothing): every loop of the building is missed. Without the repair the map check flags
/// the walls drawn twice; with it the flagged places are searched again and closed, every
/// closure correct by the ground truth, the map no longer contradicts itself and the
/// trajectory is several times closer to the truth (measured 2026-12-22: ATE 0.121 m without,
/// 0.021 m with, 16 closures; the default run with its online closures 0.033 m).
TEST_F(LoopRepairOnBuilding, MissedLoopsTheMapCheckFlagsAreClosed) {
  PipelineConfig config = DefaultPipelineConfig();
  config.loop_closure.max_candidates = 0;
  config.loop_closure.repair = false;
  const Outcome missed = RunWith(config);
  config.loop_closure.repair = true;
  const Outcome repaired = RunWith(config);
  std::cout << "ATE without the repair " << missed.ate.translation.rmse << " m, with "
            << repaired.ate.translation.rmse << " m; " << repaired.stats.repair_closures
            << " closures of " << repaired.stats.repair_searched << " pairs searched, closures "
            << repaired.closures << "\n";
  ASSERT_FALSE(missed.check.regions.empty());
  EXPECT_EQ(missed.stats.repair_searched, 0u);
  EXPECT_EQ(missed.closures.closures, 0u);
  ASSERT_GE(repaired.stats.repair_closures, 2u);
  EXPECT_EQ(repaired.closures.closures, repaired.stats.repair_closures);
  EXPECT_EQ(repaired.closures.precision, 1.0);
  EXPECT_LT(repaired.check.regions.size(), missed.check.regions.size());
  EXPECT_LT(repaired.check.contradicted, missed.check.contradicted / 2);
  EXPECT_LT(repaired.ate.translation.rmse, 0.4 * missed.ate.translation.rmse);
}

/// A map that does not contradict itself is left as it is: nothing is searched.
TEST_F(LoopRepairOnBuilding, AConsistentMapIsNotSearched) {
  const Outcome run = RunWith(DefaultPipelineConfig());
  ASSERT_TRUE(run.check.regions.empty());
  EXPECT_EQ(run.stats.repair_searched, 0u);
  EXPECT_EQ(run.stats.repair_closures, 0u);
}

}  // namespace
}  // namespace slam2d
