// SPDX-License-Identifier: MIT
// Merging two sessions mapped from unknown starts: B's keyframes placed in A's map by global
// search, the placements that agree giving B's frame in A's, inter-session closures verified
// by ICP from that alignment, then one graph optimised together.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam2d/backend/optimizer.h"
#include "slam2d/core/pose_graph.h"
#include "slam2d/pipeline/localizer.h"
#include "slam2d/pipeline/pipeline_config.h"
#include "slam2d/session/session.h"

namespace slam2d {

/// Defaults are the pipeline's own where the merge does what the pipeline does (submaps, ICP,
/// the match noise floor, the loop closures' kernel).
struct SessionMergeOptions {
  LocalizerOptions localizer;  ///< the global search of B's keyframes in A's map
  /// At most this many of B's keyframes, evenly spread along B, are placed globally.
  int max_global_searches = 60;
  /// An alignment needs this many unambiguous placements agreeing on it...
  int min_agreeing = 3;
  double agreement = 0.3;         ///< m, two placements agree within this...
  double agreement_theta = 0.05;  ///< rad, ...and this
  /// ...spread over at least this much of B's path (keyframes of one spot can all alias
  /// one look-alike spot the same way; a stretch of path rarely does).
  double min_agreeing_path = 5.0;  ///< m
  /// Inter-session closures: every closure_stride-th keyframe of B against the nearest keyframe
  /// of each traversal of A within closure_radius of its aligned pose.
  double closure_radius = 1.5;  ///< m
  int closure_stride = 2;
  double max_correction = 0.3;        ///< m, of the aligned estimate by a closure's ICP
  double max_correction_theta = 0.1;  ///< rad
  int submap_half_width = PipelineConfig{}.loop_closure.submap_half_width;
  double submap_radius = PipelineConfig{}.loop_closure.submap_radius;
  double voxel_size = PipelineConfig{}.local_map.voxel_size;
  double min_inlier_ratio = PipelineConfig{}.loop_closure.min_inlier_ratio;
  double max_rmse = PipelineConfig{}.loop_closure.max_rmse;
  IcpOptions icp = PipelineConfig{}.loop_icp;
  MatchNoiseFloor match_noise = PipelineConfig{}.match_noise;
  RobustKernel kernel = PipelineConfig{}.loop_closure.kernel;  ///< on every loop closure
  int iterations = 100;  ///< at most, Levenberg-Marquardt (the optimiser's tolerances)
};

/// One closure between the sessions: keyframe `b` of B (its merged id) measured from keyframe
/// `a` of A (T_a_b).
struct InterSessionClosure {
  NodeId a, b;
  Pose2 measured;
  double inlier_ratio = 0.0, rmse = 0.0;
};

struct SessionMerge {
  /// A's keyframes then B's, B's ids shifted by b_id_offset, every pose optimised in A's map
  /// frame; A's, B's and the inter-session edges; A's fixed nodes; A's laser and configuration.
  Session merged;
  PoseGraph graph;  ///< the merged session's graph, optimised (graph.g2o)
  std::int64_t b_id_offset = 0;
  Pose2 T_a_b;  ///< B's map frame in A's: the agreeing placements' alignment
  std::size_t global_searches = 0, placements = 0, agreeing = 0;
  std::vector<InterSessionClosure> closures;
  OptimizationSummary summary;
};

/// Merges session `b` into `a`. Throws slam2d::Error when their lasers differ, when no
/// alignment gathers min_agreeing placements (B never overlaps A's map), or when no keyframe
/// of B then matches A.
SessionMerge MergeSessions(const Session& a, const Session& b,
                           const SessionMergeOptions& options = {});

}  // namespace slam2d
