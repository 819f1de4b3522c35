// SPDX-License-Identifier: MIT
// Pinned relations-metric numbers of the raw odometry of intel.clf and aces.clf, so the metric
// (and the readers feeding it) cannot drift unnoticed.
#include <gtest/gtest.h>

#include <ostream>
#include <variant>

#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/relations.h"
#include "slam2d/eval/metrics.h"

namespace slam2d {
namespace {

/// One pose per FLASER record, at its ipc timestamp, in file order (intel's stamps step back
/// 631 times; they must not be sorted away). In these raw logs the scan pose is the odometry.
Trajectory RawOdometry(const std::string& log) {
  CarmenReader reader(log);
  Trajectory t;
  while (auto record = reader.Next()) {
    if (const auto* scan = std::get_if<LaserScan>(&*record);
        scan != nullptr && scan->sensor == "FLASER") {
      t.push_back({scan->timestamp, scan->odometry});
    }
  }
  return t;
}

struct Pinned {
  const char* log;
  const char* relations;
  std::size_t scans, count;
  double t_abs, t_abs_std, t_sq, r_abs, r_abs_std, r_sq;
};

// Reference values: computed once with an independent Python script (exact-stamp lookup of the
// FLASER odometry fields, E = (p1^-1 p2) * rel^-1, mean +- sample std, rotation in degrees), and
// matched by this implementation to < 1e-9; `slam2d eval` on the raw-odometry TUM prints the same.
const Pinned kPinned[] = {
    {"carmen/intel.clf.gz", "carmen/intel.relations", 13631, 2984, 7.372978065, 14.458720642,
     263.345349622, 39.166302117, 53.799567619, 4427.422726452},
    {"carmen/aces.clf.gz", "carmen/aces.relations", 7374, 1279, 0.563576423, 2.724720190,
     7.735913884, 2.327541364, 6.505978523, 47.712110933},
};

// Keeps gtest from dumping the struct's bytes into the test names.
void PrintTo(const Pinned& p, std::ostream* os) { *os << p.log; }

class RawOdometryRelations : public ::testing::TestWithParam<Pinned> {};

TEST_P(RawOdometryRelations, MatchesPinnedReference) {
  const Pinned& p = GetParam();
  const auto log = testing::SharedData(p.log);
  const auto rel_path = testing::SharedData(p.relations);
  SLAM2D_REQUIRE_SHARED_FILE(log);
  SLAM2D_REQUIRE_SHARED_FILE(rel_path);
  const Trajectory odom = RawOdometry(log.string());
  ASSERT_EQ(odom.size(), p.scans);
  const RelationsMetric m = ComputeRelationsMetric(odom, ReadRelations(rel_path.string()));
  EXPECT_EQ(m.count, p.count);
  EXPECT_EQ(m.scored, p.count);
  EXPECT_EQ(m.outside, 0u);
  EXPECT_EQ(m.interpolated, 0u);  // every relation stamp is a FLASER stamp
  const double tol = 1e-8;        // relative; the pinned values carry 10 significant digits
  EXPECT_NEAR(m.translation_abs_m.mean, p.t_abs, tol * p.t_abs);
  EXPECT_NEAR(m.translation_abs_m.std, p.t_abs_std, tol * p.t_abs_std);
  EXPECT_NEAR(m.translation_sq_m2.mean, p.t_sq, tol * p.t_sq);
  EXPECT_NEAR(m.rotation_abs_deg.mean, p.r_abs, tol * p.r_abs);
  EXPECT_NEAR(m.rotation_abs_deg.std, p.r_abs_std, tol * p.r_abs_std);
  EXPECT_NEAR(m.rotation_sq_deg2.mean, p.r_sq, tol * p.r_sq);
}

INSTANTIATE_TEST_SUITE_P(Carmen, RawOdometryRelations, ::testing::ValuesIn(kPinned),
                         [](const auto& info) { return info.index == 0 ? "intel" : "aces"; });

}  // namespace
}  // namespace slam2d
