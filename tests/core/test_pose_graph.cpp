// SPDX-License-Identifier: MIT
// PoseGraph's node lookup against a linear search of its nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d {
namespace {

std::size_t LinearIndexOf(const PoseGraph& g, NodeId id) {
  const auto it = std::find_if(g.nodes().begin(), g.nodes().end(),
                               [&](const Node& n) { return n.id == id; });
  return static_cast<std::size_t>(it - g.nodes().begin());
}

TEST(PoseGraph, IndexOfFindsEveryNodeWhateverItsIdsOrder) {
  std::mt19937 rng(5);
  // Ids 0..n-1 in order (the pipeline's), shuffled, with gaps, and negative.
  for (int variant = 0; variant < 4; ++variant) {
    std::vector<std::int64_t> ids(200);
    std::iota(ids.begin(), ids.end(), variant == 3 ? -100 : 0);
    if (variant >= 1) std::shuffle(ids.begin(), ids.end(), rng);
    if (variant == 2) {
      for (auto& id : ids) id = 3 * id + 1;
    }
    PoseGraph g;
    for (const std::int64_t id : ids) g.AddNode(NodeId(id), Pose2());
    for (const std::int64_t id : ids) {
      EXPECT_EQ(g.IndexOf(NodeId(id)), LinearIndexOf(g, NodeId(id))) << "variant " << variant;
    }
    // An id that is some node's index but no node's id is still not found.
    for (std::int64_t probe = -150; probe < 700; ++probe) {
      if (std::find(ids.begin(), ids.end(), probe) != ids.end()) continue;
      EXPECT_THROW(g.IndexOf(NodeId(probe)), Error) << probe;
    }
  }
}

}  // namespace
}  // namespace slam2d
