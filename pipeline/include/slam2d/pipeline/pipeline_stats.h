// SPDX-License-Identifier: MIT
// What a pipeline run did: counts, per-stage times, degraded conditions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace slam2d {

struct PipelineStats {
  std::size_t scans = 0;
  std::size_t keyframes = 0;
  std::size_t tracking_icp_failures = 0;    ///< scans placed by odometry alone
  std::size_t tracking_researched = 0;      ///< poor matches searched again (TrackingRecoveryOptions)
  std::size_t tracking_recovered = 0;       ///< ...and replaced by the re-search's better match
  std::size_t tracking_poor_placed_by_odometry = 0;  ///< ...or still poor, placed by odometry
  /// Scan points left out of tracking and loop closure: seen through before (DynamicFilterOptions).
  std::size_t moved_points = 0;
  std::size_t tracking_polished_again = 0;  ///< good matches given a second polish (TrackingPolishOptions)
  std::size_t degenerate_matches = 0;       ///< scans where ICP was degenerate (leaned on odometry)
  std::size_t empty_scans = 0;              ///< scans with too few valid points
  std::size_t sparse_scans = 0;             ///< enough points, but few beams returned (InputChecks)
  std::size_t timestamps_backwards = 0;     ///< scans stamped earlier than the one before
  std::size_t beam_count_changes = 0;       ///< scans whose beam count differs from the previous
  std::size_t time_gaps = 0;                ///< stamps step forward by more than max_time_gap
  double longest_time_gap = 0.0;            ///< s, longest forward step between consecutive scans
  std::size_t loop_candidates = 0;          ///< candidates verified
  std::size_t loop_closures = 0;            ///< accepted
  std::size_t loop_rejected_icp = 0;        ///< ICP did not converge / low overlap / high RMSE
  std::size_t loop_rejected_degenerate = 0;  ///< the match was degenerate (a corridor)
  std::size_t loop_degenerate_partial = 0;   ///< degenerate closures kept without their axis
  std::size_t loop_ambiguous_partial = 0;    ///< ambiguous closures kept without that direction
  std::size_t loop_rejected_alias = 0;  ///< ambiguous, correcting by half its alias period or more
  std::size_t loop_rejected_outside_window = 0;  ///< ICP carried the match out of the search window
  std::size_t loop_rejected_gate = 0;       ///< inconsistent with the graph (chi2 gate)
  std::size_t loop_chain_gated = 0;  ///< candidates gated with the keyframe chain's covariance
  std::size_t refined_closures = 0;         ///< added by the dense refinement after the online pass
  std::size_t refined_degenerate_partial = 0;  ///< of those, degenerate, kept without their axis
  std::size_t optimizations = 0;            ///< re-optimisations on loop closure
  std::vector<double> optimization_ms;      ///< latency of each re-optimisation
  double preprocess_s = 0.0, tracking_s = 0.0, loop_search_s = 0.0, optimize_s = 0.0;
  double final_optimize_s = 0.0;
  double first_timestamp = 0.0, last_timestamp = 0.0;
  std::vector<std::string> warnings;        ///< degraded conditions, said once each
};

}  // namespace slam2d
