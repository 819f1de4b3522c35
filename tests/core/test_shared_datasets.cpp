// SPDX-License-Identifier: MIT
// The readers on the real datasets of ../shared/data, against the counts in its README.
#include <gtest/gtest.h>

#include <cmath>
#include <unordered_set>

#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/relations.h"

namespace slam2d {
namespace {

using slam2d::testing::SharedData;

struct LogCounts {
  std::size_t flaser = 0, odom = 0, other = 0;
  std::size_t beams_min = SIZE_MAX, beams_max = 0;
  double first = INFINITY, last = -INFINITY;
  std::unordered_set<double> scan_stamps;
  double max_range = 0.0;
};

LogCounts CountLog(const std::string& path) {
  LogCounts c;
  CarmenReader reader(path);
  c.max_range = reader.flaserMaxRange();
  while (auto r = reader.Next()) {
    double t = 0.0;
    if (auto* s = std::get_if<LaserScan>(&*r)) {
      ++c.flaser;
      c.beams_min = std::min(c.beams_min, s->ranges.size());
      c.beams_max = std::max(c.beams_max, s->ranges.size());
      c.scan_stamps.insert(s->timestamp);
      t = s->timestamp;
    } else if (auto* o = std::get_if<OdometryRecord>(&*r)) {
      ++c.odom;
      t = o->timestamp;
    } else {
      ++c.other;
      continue;
    }
    c.first = std::min(c.first, t);
    c.last = std::max(c.last, t);
  }
  return c;
}

TEST(SharedDatasets, IntelLog) {
  const auto path = SharedData("carmen/intel.clf.gz");
  SLAM2D_REQUIRE_SHARED_FILE(path);
  const LogCounts c = CountLog(path.string());
  EXPECT_EQ(c.flaser, 13631u);
  EXPECT_EQ(c.odom, 26915u);
  EXPECT_EQ(c.beams_min, 180u);
  EXPECT_EQ(c.beams_max, 180u);
  EXPECT_NEAR(c.last - c.first, 2691.3, 0.05);
  EXPECT_NEAR(c.max_range, 81.83, 1e-9);  // the "no return" value the README names

  const auto rel_path = SharedData("carmen/intel.relations");
  SLAM2D_REQUIRE_SHARED_FILE(rel_path);
  const auto relations = ReadRelations(rel_path.string());
  EXPECT_EQ(relations.size(), 2984u);
  std::size_t missing = 0;
  for (const Relation& r : relations) {
    missing += c.scan_stamps.count(r.t1) == 0;
    missing += c.scan_stamps.count(r.t2) == 0;
  }
  EXPECT_EQ(missing, 0u) << "relation timestamps not found among FLASER ipc timestamps";
}

TEST(SharedDatasets, AcesLog) {
  const auto path = SharedData("carmen/aces.clf.gz");
  SLAM2D_REQUIRE_SHARED_FILE(path);
  const LogCounts c = CountLog(path.string());
  EXPECT_EQ(c.flaser, 7374u);
  EXPECT_EQ(c.odom, 7375u);
  EXPECT_NEAR(c.max_range, 50.0, 1e-9);
  const auto relations = ReadRelations(SharedData("carmen/aces.relations").string());
  EXPECT_EQ(relations.size(), 1279u);
  std::size_t missing = 0;
  for (const Relation& r : relations) missing += !c.scan_stamps.count(r.t1) + !c.scan_stamps.count(r.t2);
  EXPECT_EQ(missing, 0u);
}

TEST(SharedDatasets, CorrectedGfsLogReads) {
  const auto path = SharedData("carmen/intel-corrected.gfs.log");
  SLAM2D_REQUIRE_SHARED_FILE(path);
  const LogCounts c = CountLog(path.string());
  EXPECT_EQ(c.flaser, 910u);
  EXPECT_EQ(c.odom, 14541u);
}

struct GraphCase {
  const char* file;
  std::size_t vertices, edges;
  bool has_vertices;
};

void PrintTo(const GraphCase& gc, std::ostream* os) { *os << gc.file; }

class SharedGraphs : public ::testing::TestWithParam<GraphCase> {};

TEST_P(SharedGraphs, CountsMatchTheReadme) {
  const GraphCase& gc = GetParam();
  const auto path = SharedData(std::string("posegraphs/") + gc.file);
  SLAM2D_REQUIRE_SHARED_FILE(path);
  const GraphReadResult r = ReadGraph(path.string());
  EXPECT_EQ(r.graph.numNodes(), gc.vertices);
  EXPECT_EQ(r.graph.numEdges(), gc.edges);
  EXPECT_EQ(r.has_vertices, gc.has_vertices);
  EXPECT_EQ(r.graph.ConnectedComponents().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(
    Readme, SharedGraphs,
    ::testing::Values(GraphCase{"g2o/intel.g2o", 943, 1837, true},
                      GraphCase{"g2o/manhattanOlson3500.g2o", 3500, 5598, true},
                      GraphCase{"carlone/input_INTEL_g2o.g2o", 1228, 1483, true},
                      GraphCase{"carlone/INTEL_P_toro.graph", 1228, 1505, true},
                      GraphCase{"carlone/input_M3500_g2o.g2o", 3500, 5453, true},
                      GraphCase{"carlone/input_M3500b_g2o.g2o", 3500, 5453, true},
                      GraphCase{"carlone/M3500_P_toro.graph", 3500, 5453, true},
                      GraphCase{"sesync/intel.g2o", 1728, 2512, true},
                      GraphCase{"sesync/manhattan.g2o", 3500, 5453, false},
                      GraphCase{"sesync/city10000.g2o", 10000, 20687, true},
                      GraphCase{"sesync/ais2klinik.g2o.gz", 15115, 16727, true},
                      GraphCase{"sesync/kitti_00.g2o", 4541, 4677, false},
                      GraphCase{"vertigo/ring.g2o", 434, 459, true},
                      GraphCase{"vertigo/ringCity.g2o", 2361, 3261, true},
                      GraphCase{"toro/w10000.graph.gz", 10000, 64311, true},
                      GraphCase{"isam/city10000.txt", 10000, 20687, false}),
    [](const auto& info) {
      std::string name = info.param.file;
      for (char& ch : name) if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

}  // namespace
}  // namespace slam2d
