// SPDX-License-Identifier: MIT
#include "slam2d/config/stats_fields.h"

namespace slam2d {
namespace {

using S = PipelineStats;

// clang-format off
constexpr StatsField kFields[] = {
    {"", "scans", &S::scans, "", "laser scans read"},
    {"", "keyframes", &S::keyframes, "", "keyframes made (pose-graph nodes)"},
    {"loop_closures", "candidates_verified", &S::loop_candidates, "",
     "candidates verified (loop_closure.max_candidates per keyframe at most)"},
    {"loop_closures", "accepted", &S::loop_closures, "", "closures accepted in the online pass"},
    {"loop_closures", "added_by_refinement", &S::refined_closures, "",
     "closures added by the dense refinement after the online pass"},
    {"loop_closures", "refinement_degenerate_kept_partial", &S::refined_degenerate_partial, "",
     "of those, degenerate ones kept without their axis"},
    {"loop_closures", "added_by_repair", &S::repair_closures, "",
     "closures added where the map check found a loop missed (loop_closure.repair)"},
    {"loop_closures", "repair_pairs_searched", &S::repair_searched, "",
     "keyframe pairs the repair searched"},
    {"loop_closures", "repair_rejected_as_outliers", &S::repair_rejected_as_outliers, "",
     "closures the repair matched and left out: optimised in, they disagreed with the others"},
    {"loop_closures", "repair_rejected_by_map_check", &S::repair_rejected_by_map_check, "",
     "closures the repair matched and left out: optimised in, the map still contradicted itself"},
    {"loop_closures", "gated_with_the_chain_covariance", &S::loop_chain_gated, "",
     "candidates gated with the keyframe chain's covariance (loop_closure.chain_gate)"},
    {"loop_closures", "rejected_by_icp", &S::loop_rejected_icp, "",
     "rejected: ICP did not converge, or too little overlap, or too large an RMSE"},
    {"loop_closures", "rejected_degenerate", &S::loop_rejected_degenerate, "",
     "rejected: the match was degenerate (a corridor) and loop_closure.accept_degenerate is off"},
    {"loop_closures", "degenerate_kept_partial", &S::loop_degenerate_partial, "",
     "degenerate closures kept without their axis"},
    {"loop_closures", "ambiguous_kept_partial", &S::loop_ambiguous_partial, "",
     "ambiguous closures kept without the direction between their two placements"},
    {"loop_closures", "rejected_ambiguous_beyond_half_period", &S::loop_rejected_alias, "",
     "rejected: ambiguous, and correcting the estimate by half its alias period or more"},
    {"loop_closures", "rejected_outside_search_window", &S::loop_rejected_outside_window, "",
     "rejected: ICP carried the match out of the correlative search's window"},
    {"loop_closures", "rejected_by_chi2_gate", &S::loop_rejected_gate, "",
     "rejected: inconsistent with the graph (loop_closure.chi2_gate)"},
    {"loop_closures", "rejected_by_free_space", &S::loop_rejected_free_space, "",
     "rejected: one keyframe's neighbours saw through the other's points "
     "(loop_closure.max_free_space_conflict)"},
    {"loop_closures", "refinement_rejected_by_free_space", &S::refined_rejected_free_space, "",
     "closures the refinement found and left out for the same reason"},
    {"loop_closures", "rejected_by_context_check", &S::loop_rejected_context, "",
     "rejected: a wide search the recent keyframes' context did not confirm "
     "(loop_closure.context_window)"},
    {"loop_closures", "beyond_fixed_8m_3m_caps", &S::loop_beyond_fixed_caps, "",
     "accepted closures out of reach of a fixed 8 m search radius and 3 m window: the candidate "
     "farther than 8 m from the estimate, or a correction over 3 m"},
    {"tracking", "icp_failures_placed_by_odometry", &S::tracking_icp_failures, "",
     "scans whose tracking ICP failed, placed by odometry alone"},
    {"tracking", "poor_matches_searched_again", &S::tracking_researched, "",
     "poor tracking matches searched again (tracking_recovery)"},
    {"tracking", "recovered_by_the_search", &S::tracking_recovered, "",
     "of those, replaced by the search's better match"},
    {"tracking", "poor_matches_placed_by_odometry", &S::tracking_poor_placed_by_odometry, "",
     "poor matches contradicting odometry, placed by odometry "
     "(tracking_recovery.odometry_when_poor)"},
    {"tracking", "good_matches_polished_again", &S::tracking_polished_again, "",
     "good matches given a second polish (tracking_polish)"},
    {"tracking", "moved_points_left_out", &S::moved_points, "",
     "scan points left out of tracking and loop closure as seen through before (dynamic_filter)"},
    {"tracking", "degenerate_matches", &S::degenerate_matches, "",
     "scans whose tracking match was degenerate (leaned on odometry along the weak direction)"},
    {"tracking", "scans_predicted_by_constant_velocity", &S::tracking_constant_velocity, "",
     "scans whose motion was predicted from the previous matches, not by odometry "
     "(motion_prior)"},
    {"tracking", "scans_with_too_few_points", &S::empty_scans, "",
     "scans with too few valid points to match"},
    {"tracking", "scans_with_few_returns", &S::sparse_scans, "",
     "scans with enough points but returns on few beams (input.min_return_fraction)"},
    {"reoptimizations", "count", &S::optimizations, "", "re-optimisations on loop closure"},
    {"time_s", "preprocess", &S::preprocess_s, "s", "turning scans into points"},
    {"time_s", "tracking", &S::tracking_s, "s", "tracking scans against the local map"},
    {"time_s", "loop_search", &S::loop_search_s, "s", "searching and verifying loop closures"},
    {"time_s", "reoptimize", &S::optimize_s, "s", "re-optimising on loop closures"},
    {"time_s", "final_optimize", &S::final_optimize_s, "s",
     "the final optimisations, before and after the refinement"},
    {"time_s", "final_refinement", &S::final_refinement_s, "s",
     "the final search for closures the online search missed (loop_closure.refine_*)"},
    {"time_s", "map_check", &S::map_check_s, "s",
     "checking the map against its own scans (map_consistency)"},
    {"input_issues", "timestamps_backwards", &S::timestamps_backwards, "",
     "scans stamped earlier than the one before"},
    {"input_issues", "beam_count_changes", &S::beam_count_changes, "",
     "scans whose beam count differs from the one before"},
    {"input_issues", "time_gaps", &S::time_gaps, "",
     "forward steps between scans' stamps longer than input.max_time_gap"},
    {"input_issues", "longest_time_gap_s", &S::longest_time_gap, "s",
     "the longest forward step between consecutive scans' stamps"},
};
// clang-format on

}  // namespace

std::span<const StatsField> PipelineStatsFields() { return kFields; }

}  // namespace slam2d
