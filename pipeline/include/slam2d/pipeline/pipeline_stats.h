// SPDX-License-Identifier: MIT
// What a pipeline run did: counts, per-stage times, degraded conditions. What each member
// counts, and its key in `slam2d run`'s report.json, is written once, in the statistics table
// of the config library (config/src/stats_fields.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace slam2d {

struct PipelineStats {
  std::size_t scans = 0;
  std::size_t keyframes = 0;
  std::size_t tracking_icp_failures = 0;
  std::size_t tracking_researched = 0;  ///< TrackingRecoveryOptions
  std::size_t tracking_recovered = 0;
  std::size_t tracking_poor_placed_by_odometry = 0;
  std::size_t moved_points = 0;             ///< DynamicFilterOptions
  std::size_t tracking_polished_again = 0;  ///< TrackingPolishOptions
  std::size_t degenerate_matches = 0;
  std::size_t tracking_constant_velocity = 0;  ///< MotionPriorOptions
  std::size_t empty_scans = 0;
  std::size_t sparse_scans = 0;  ///< InputChecks
  std::size_t timestamps_backwards = 0;
  std::size_t beam_count_changes = 0;
  std::size_t time_gaps = 0;      ///< InputChecks::max_time_gap
  double longest_time_gap = 0.0;  ///< s
  std::size_t loop_candidates = 0;
  std::size_t loop_closures = 0;
  std::size_t loop_rejected_icp = 0;
  std::size_t loop_rejected_degenerate = 0;
  std::size_t loop_degenerate_partial = 0;
  std::size_t loop_ambiguous_partial = 0;
  std::size_t loop_rejected_alias = 0;
  std::size_t loop_rejected_outside_window = 0;
  std::size_t loop_rejected_context = 0;  ///< LoopClosureOptions::context_window
  std::size_t loop_rejected_gate = 0;
  std::size_t loop_rejected_free_space = 0;  ///< LoopClosureOptions::max_free_space_conflict
  std::size_t refined_rejected_free_space = 0;
  std::size_t loop_chain_gated = 0;
  std::size_t loop_beyond_fixed_caps = 0;  ///< out of reach of a fixed 8 m radius, 3 m window
  /// m, of each keyframe's search with candidates (loop_closure.path_regions: of each candidate)
  std::vector<float> loop_search_radii;
  std::vector<float> loop_linear_windows;  ///< m, of each correlative search of a candidate
  std::size_t refined_closures = 0;
  std::size_t refined_degenerate_partial = 0;
  /// LoopClosureOptions::repair: closures added, keyframe pairs searched, matched closures left
  /// out as disagreeing with the others, and those the map check turned down.
  std::size_t repair_closures = 0;
  std::size_t repair_searched = 0;
  std::size_t repair_rejected_as_outliers = 0;
  std::size_t repair_rejected_by_map_check = 0;
  std::size_t optimizations = 0;
  std::vector<double> optimization_ms;  ///< ms, latency of each re-optimisation
  double preprocess_s = 0.0, tracking_s = 0.0, loop_search_s = 0.0, optimize_s = 0.0;  ///< s
  double final_optimize_s = 0.0;  ///< s, the final optimisations (before and after refinement)
  double final_refinement_s = 0.0;  ///< s, the final search for closures (RefineClosures)
  double map_check_s = 0.0;                            ///< s, MapConsistencyOptions
  double first_timestamp = 0.0, last_timestamp = 0.0;  ///< s, of the first and last scan
  std::vector<std::string> warnings;                   ///< degraded conditions, said once each
};

}  // namespace slam2d
