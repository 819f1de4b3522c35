// SPDX-License-Identifier: MIT
// Pose-graph files: g2o (VERTEX_SE2/EDGE_SE2/FIX), TORO (VERTEX2/EDGE2), iSAM (EDGE2/ODOMETRY).
#pragma once

#include <cstddef>
#include <string>

#include "slam2d/core/pose_graph.h"

namespace slam2d {

enum class GraphFormat { kAuto, kG2o, kToro, kIsam };

struct GraphReadResult {
  PoseGraph graph;
  GraphFormat format = GraphFormat::kAuto;
  /// False when the file held edges only: nodes were created from the edges at the identity
  /// pose and the caller must build an initial guess (e.g. a spanning tree).
  bool has_vertices = true;
};

/// Reads a pose graph. kAuto picks the format from the extension (.g2o, .graph) or else from
/// the first record. Edge kinds: consecutive ids -> odometry, others -> loop closure.
/// Throws ParseError naming the line on: unknown records, wrong field counts, non-numeric or
/// non-finite fields, duplicate vertices, edges to missing vertices (when the file has
/// vertices), non-positive-definite information.
GraphReadResult ReadGraph(const std::string& path, GraphFormat format = GraphFormat::kAuto);

/// Writes g2o atomically: VERTEX_SE2, FIX, EDGE_SE2 with the upper triangle of the information.
void WriteG2o(const std::string& path, const PoseGraph& graph);
/// Writes TORO atomically (information order xx xy yy tt xt yt).
void WriteToro(const std::string& path, const PoseGraph& graph);

const char* ToString(GraphFormat format);

}  // namespace slam2d
