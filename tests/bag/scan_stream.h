// SPDX-License-Identifier: MIT
// The scans a LogReader gives, and their comparison with the CARMEN reader's.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <variant>
#include <vector>

#include "slam2d/bag/log_reader.h"

namespace slam2d::testing {

/// The first `max` scans of `reader`'s stream (its other records skipped).
inline std::vector<LaserScan> Scans(LogReader& reader, std::size_t max = 1u << 30) {
  std::vector<LaserScan> scans;
  while (scans.size() < max) {
    auto record = reader.Next();
    if (!record) break;
    if (auto* s = std::get_if<LaserScan>(&*record)) scans.push_back(std::move(*s));
  }
  return scans;
}

/// `got` holds `expected`'s scans: stamps, ranges, beam geometry and odometry exactly, the
/// odometry's heading (written through a quaternion) within an ulp, no sensor offset.
inline void ExpectSameScans(const std::vector<LaserScan>& expected,
                            const std::vector<LaserScan>& got) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const LaserScan& a = expected[i];
    const LaserScan& b = got[i];
    ASSERT_EQ(b.timestamp, a.timestamp) << i;
    ASSERT_EQ(b.ranges, a.ranges) << i;
    ASSERT_EQ(b.angle_min, a.angle_min) << i;
    ASSERT_EQ(b.angle_increment, a.angle_increment) << i;
    ASSERT_EQ(b.max_range, a.max_range) << i;
    ASSERT_EQ(b.odometry.x(), a.odometry.x()) << i;
    ASSERT_EQ(b.odometry.y(), a.odometry.y()) << i;
    ASSERT_NEAR(b.odometry.theta(), a.odometry.theta(), 1e-15) << i;
    ASSERT_EQ(b.pose.x(), b.odometry.x()) << i;
    ASSERT_EQ(b.sensor_offset.translation().norm(), 0.0) << i;
    ASSERT_EQ(b.sensor_offset.theta(), 0.0) << i;
  }
}

}  // namespace slam2d::testing
