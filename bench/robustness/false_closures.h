// SPDX-License-Identifier: MIT
// False loop closures for robustness experiments, and the error of an estimate to a reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d::bench {

struct FalseClosureOptions {
  double max_translation = 10.0;  ///< measurement x, y ~ U(-this, this), m
  std::uint64_t seed = 42;        ///< fixed: every run injects the same edges
};

/// Appends `count` false loop closures to `graph`: node pairs drawn uniformly among pairs that
/// are not consecutive ids (so the reader's rule would call them loop closures), measurement
/// x, y ~ U(-max_translation, max_translation), theta ~ U(-pi, pi), information copied from a
/// randomly chosen true loop closure of the graph (identity when it has none), kind
/// kLoopClosure. Returns the indices of the added edges.
std::vector<std::size_t> AddFalseClosures(PoseGraph& graph, std::size_t count,
                                          const FalseClosureOptions& options = {});

/// Absolute trajectory error of `estimate` against `reference` (matched by node order; same
/// size): RMSE of the position differences, m, after the rigid 2-D alignment
/// (AlignRigid2D, Umeyama/Horn) of the estimate onto the reference.
double AlignedAte(const std::vector<Pose2>& estimate, const std::vector<Pose2>& reference);

/// Node poses of `graph` in node order.
std::vector<Pose2> Poses(const PoseGraph& graph);

}  // namespace slam2d::bench
