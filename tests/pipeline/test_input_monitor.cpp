// SPDX-License-Identifier: MIT
// The input checks: each degraded condition counted exactly, each warning said once.
#include <gtest/gtest.h>

#include "input_monitor.h"

namespace slam2d::pipeline {
namespace {

LaserScan Scan(double stamp, std::size_t beams, std::size_t returns) {
  LaserScan s;
  s.timestamp = stamp;
  s.angle_min = -1.5;
  s.angle_increment = 3.0 / static_cast<double>(beams);
  s.max_range = 30.0;
  s.ranges.assign(beams, 30.0f);  // no return
  for (std::size_t i = 0; i < returns; ++i) s.ranges[i] = 5.0f;
  return s;
}

TEST(InputMonitor, CountsBackwardStampsGapsAndBeamChanges) {
  InputChecks checks;
  checks.max_time_gap = 5.0;
  InputMonitor m(checks);
  Warnings w;
  // 0 -> 1 -> 0.5 (back) -> 10 (a 9.5 s gap) -> 10.2 -> 17 (a 6.8 s gap) -> 16 (back)
  const double stamps[] = {0.0, 1.0, 0.5, 10.0, 10.2, 17.0, 16.0};
  const std::size_t beams[] = {180, 180, 180, 360, 360, 180, 180};
  for (int i = 0; i < 7; ++i) m.CheckScan(Scan(stamps[i], beams[i], beams[i]), w);
  const InputCounts& c = m.counts();
  EXPECT_EQ(c.scans, 7u);
  EXPECT_EQ(c.timestamps_backwards, 2u);
  EXPECT_EQ(c.time_gaps, 2u);
  EXPECT_DOUBLE_EQ(c.longest_time_gap, 9.5);
  EXPECT_EQ(c.beam_count_changes, 2u);
  EXPECT_DOUBLE_EQ(c.first_timestamp, 0.0);
  EXPECT_DOUBLE_EQ(c.last_timestamp, 16.0);
  // Three conditions, each said once however often it happened.
  ASSERT_EQ(w.list().size(), 3u);
  EXPECT_NE(w.list()[0].find("backwards"), std::string::npos);
  EXPECT_NE(w.list()[1].find("9.5 s before the scan at t=10.000"), std::string::npos);
  EXPECT_NE(w.list()[2].find("beam count"), std::string::npos);
}

TEST(InputMonitor, TellsEmptyAndSparseScans) {
  InputChecks checks;
  checks.min_return_fraction = 0.25;
  InputMonitor m(checks);
  Warnings w;
  const LaserScan full = Scan(0.0, 100, 100), sparse = Scan(1.0, 100, 24),
                  edge = Scan(2.0, 100, 25);
  EXPECT_TRUE(m.CheckPoints(full, 100, 10, w));
  EXPECT_TRUE(m.CheckPoints(sparse, 24, 10, w));  // enough points, few returns
  EXPECT_TRUE(m.CheckPoints(edge, 25, 10, w));    // exactly the fraction: not sparse
  EXPECT_FALSE(m.CheckPoints(full, 9, 10, w));    // preprocessing kept too few
  EXPECT_EQ(m.counts().sparse_scans, 1u);
  EXPECT_EQ(m.counts().empty_scans, 1u);
  EXPECT_EQ(w.list().size(), 2u);
}

}  // namespace
}  // namespace slam2d::pipeline
