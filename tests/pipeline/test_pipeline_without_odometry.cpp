// SPDX-License-Identifier: MIT
// A log without odometry (as many ROS bags are): the shipped office log with its odometry
// taken out, tracked by constant velocity, against the same log with odometry and the
// simulator's exact relations.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "pipeline_test_util.h"
#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/relations.h"
#include "slam2d/eval/metrics.h"

namespace slam2d {
namespace {

std::vector<LaserScan> OfficeScans() {
  CarmenReader reader(testing::SourcePath("data/office/log.clf.gz").string());
  std::vector<LaserScan> scans;
  while (auto record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) scans.push_back(*scan);
  }
  return scans;
}

double RelationsError(const Trajectory& estimate) {
  const std::vector<Relation> relations =
      ReadRelations(testing::SourcePath("data/office/relations").string());
  const RelationsMetric m = ComputeRelationsMetric(estimate, relations);
  EXPECT_EQ(m.scored, m.count);
  return m.translation_abs_m.mean;
}

TEST(PipelineWithoutOdometry, OfficeMapsWithin1_5TimesTheRelationsErrorWithOdometry) {
  std::vector<LaserScan> scans = OfficeScans();
  ASSERT_GT(scans.size(), 1000u);
  const testing::RunResult with = testing::RunPipeline(scans);
  for (LaserScan& s : scans) {
    s.odometry = s.pose = Pose2();
    s.has_odometry = false;
  }
  const testing::RunResult without = testing::RunPipeline(scans);
  ASSERT_EQ(without.trajectory.size(), scans.size());
  const double e_with = RelationsError(with.trajectory);
  const double e_without = RelationsError(without.trajectory);
  std::cout << "office relations error: with odometry " << e_with << " m, without "
            << e_without << " m\n";
  EXPECT_EQ(with.stats.tracking_constant_velocity, 0u);
  EXPECT_EQ(without.stats.tracking_constant_velocity, scans.size() - 1);
  EXPECT_GT(without.closures, 0u);
  EXPECT_LE(e_without, 1.5 * e_with);
  const auto& w = without.stats.warnings;
  EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("no odometry") != std::string::npos;
  }));
}

}  // namespace
}  // namespace slam2d
