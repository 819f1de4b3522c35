// SPDX-License-Identifier: MIT
// A `slam2d run` output's keyframe graph with the stamps its nodes need for scoring.
#pragma once

#include <string>

#include "slam2d/core/pose_graph.h"

namespace slam2d {

/// Reads `graph_path` (graph.g2o, whose nodes carry no stamps) and stamps its nodes from
/// `keyframes_path` (keyframes.tum: one pose per node, in node-id order, as `slam2d run` writes
/// them). Throws slam2d::Error naming keyframes_path when the two do not belong together: a
/// different number of poses, or a pose that is not its node's (to 1e-3).
PoseGraph ReadStampedGraph(const std::string& graph_path, const std::string& keyframes_path);

}  // namespace slam2d
