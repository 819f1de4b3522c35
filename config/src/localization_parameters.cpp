// SPDX-License-Identifier: MIT
// The table of the pipeline's parameters (see pipeline_parameters.h): localisation in a saved
// map.
#include "parameter_rows.h"

namespace slam2d {

void AddLocalizationRows(ParameterRows& rows) {
  using Lo = LocalizerOptions;
  constexpr auto kLo = &PipelineConfig::localization;
  // clang-format off
  rows.insert(rows.end(), {
    {"localization", "map_voxel_size", At<kLo, &Lo::map_voxel_size>, "m",
     "the session's keyframe points are merged on a grid of this edge into the map matched "
     "against (0 = every point)", 0, 10},
    {"localization", "min_inlier_ratio", At<kLo, &Lo::min_inlier_ratio>, "",
     "a match is good when its inliers reach this fraction of the scan's points...", 0, 1},
    {"localization", "max_rmse", At<kLo, &Lo::max_rmse>, "m",
     "...and their RMSE stays below this; a scan without a good match is placed by the motion "
     "prior and not counted as localised", 0, 10},
    {"localization", "lost_after", At<kLo, &Lo::lost_after>, "",
     "this many poor matches in a row: the robot is lost (carried elsewhere, or off the map) "
     "and searched for globally again", 1, 1e6},
    {"localization", "global_angular_step", At<kLo, &Lo::global_angular_step>, "rad",
     "heading step of the global search (ICP refines the placement it finds)", 1e-4, 1},
    {"localization", "global_min_score", At<kLo, &Lo::global_min_score>, "",
     "a best placement of the global search scoring less than this (mean likelihood of its "
     "points, in [0, 1]) is no placement", 0, 1},
    {"localization", "ambiguity_distance", At<kLo, &Lo::ambiguity_distance>, "m",
     "a placement with another farther than this scoring ambiguity_ratio of it is ambiguous "
     "(a row of identical rooms): the search waits for a later scan...", 0, 1000},
    {"localization", "ambiguity_ratio", At<kLo, &Lo::ambiguity_ratio>, "",
     "...see ambiguity_distance", 0, 1},
    {"localization", "confirm_scans", At<kLo, &Lo::confirm_scans>, "",
     "good matches in a row, from a global placement on, that confirm it", 0, 1000},
    {"localization", "search_every", At<kLo, &Lo::search_every>, "",
     "while searching, the global search runs on every this-many-th scan", 1, 1000},
  });
  // clang-format on
  AddGridRows<kLo, &Lo::global_grid>(rows, "localization");
  AddIcpRows<kLo, &Lo::icp>(rows, "localization_icp");
}

}  // namespace slam2d
