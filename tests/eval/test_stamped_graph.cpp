// SPDX-License-Identifier: MIT
// ReadStampedGraph: a run's graph.g2o stamped from its keyframes.tum, and the mismatches it
// must refuse.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/stamped_graph.h"

namespace slam2d {
namespace {

namespace fs = std::filesystem;

struct RunFiles {
  fs::path dir, graph, keyframes;
};

/// A three-node graph written out of id order (ids 7, 2, 5) and its keyframes in id order.
RunFiles WriteRun(const std::string& name) {
  RunFiles r;
  r.dir = fs::temp_directory_path() / ("slam2d_test_stamped_graph_" + name);
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  r.graph = r.dir / "graph.g2o";
  r.keyframes = r.dir / "keyframes.tum";
  PoseGraph g;
  g.AddNode(NodeId(7), Pose2(3.0, 1.0, 0.5));
  g.AddNode(NodeId(2), Pose2(0.0, 0.0, 0.0));
  g.AddNode(NodeId(5), Pose2(1.0, 2.0, -0.25));
  Edge e;
  e.from = NodeId(2);
  e.to = NodeId(5);
  e.measurement = Pose2(1.0, 2.0, -0.25);
  g.AddEdge(e);
  WriteG2o(r.graph.string(), g);
  WriteTum(
      r.keyframes.string(),
      {{10.0, Pose2(0.0, 0.0, 0.0)}, {11.5, Pose2(1.0, 2.0, -0.25)}, {13.0, Pose2(3.0, 1.0, 0.5)}});
  return r;
}

TEST(StampedGraph, StampsNodesInIdOrder) {
  const RunFiles r = WriteRun("ok");
  const PoseGraph g = ReadStampedGraph(r.graph.string(), r.keyframes.string());
  ASSERT_EQ(g.numNodes(), 3u);
  for (const Node& n : g.nodes()) {
    const double expected = n.id == NodeId(2) ? 10.0 : n.id == NodeId(5) ? 11.5 : 13.0;
    EXPECT_DOUBLE_EQ(n.timestamp, expected) << n.id;
  }
  fs::remove_all(r.dir);
}

TEST(StampedGraph, RefusesKeyframesOfAnotherRun) {
  const RunFiles r = WriteRun("bad");
  auto expect_error = [&](const Trajectory& keyframes, const std::string& needle) {
    WriteTum(r.keyframes.string(), keyframes);
    try {
      ReadStampedGraph(r.graph.string(), r.keyframes.string());
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(r.keyframes.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expect_error({{10.0, Pose2()}, {11.0, Pose2(1.0, 2.0, -0.25)}}, "2 poses, but");
  expect_error({{10.0, Pose2()}, {11.0, Pose2(1.0, 2.1, -0.25)}, {12.0, Pose2(3.0, 1.0, 0.5)}},
               "pose 2 ");
  fs::remove_all(r.dir);
}

}  // namespace
}  // namespace slam2d
