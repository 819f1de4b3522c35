// SPDX-License-Identifier: MIT
// The table of the pipeline's parameters (see pipeline_parameters.h): the map's check of
// itself.
#include "parameter_rows.h"

namespace slam2d {

void AddMapConsistencyRows(ParameterRows& rows) {
  using Mc = MapConsistencyOptions;
  constexpr auto kMc = &PipelineConfig::map_consistency;
  // clang-format off
  rows.insert(rows.end(), {
    {"map_consistency", "enabled", At<kMc, &Mc::enabled>, "",
     "check the map against its own scans after the final optimisation"},
    {"map_consistency", "min_time_gap", At<kMc, &Mc::min_time_gap>, "s",
     "a keyframe's endpoints are tested against keyframes at least this far from it in time "
     "(another pass through the place, not the robot's own recent view)", 0, 1e9},
    {"map_consistency", "view_radius", At<kMc, &Mc::view_radius>, "m",
     "...within this distance of it...", 0.1, 100},
    {"map_consistency", "max_views", At<kMc, &Mc::max_views>, "",
     "...at most this many, the nearest keyframe of each other traversal, nearest first",
     1, 100},
    {"map_consistency", "traversal_gap", At<kMc, &Mc::traversal_gap>, "",
     "keyframes more than this many indices apart belong to different traversals", 1, 1e6},
    {"map_consistency", "beam_stride", At<kMc, &Mc::beam_stride>, "",
     "every this-many-th beam of a keyframe is tested", 1, 1000},
    {"map_consistency", "max_point_range", At<kMc, &Mc::max_point_range>, "m",
     "endpoints farther than this from their sensor are not tested", 0, 1e3},
    {"map_consistency", "margin", At<kMc, &Mc::margin>, "m",
     "both beams of a view beside an endpoint must end this much beyond it to see through it",
     0, 100},
    {"map_consistency", "own_offset", At<kMc, &Mc::own_offset>, "",
     "a contradicted endpoint must also be hit by the keyframe this many indices before or "
     "after its own: a static structure of its traversal, not a person walking by", 1, 1000},
    {"map_consistency", "region_cell", At<kMc, &Mc::region_cell>, "m",
     "contradicted endpoints are binned in cells this wide; a cell with at least "
     "min_cell_beams of them, spread min_cell_linearity times more along their main axis than "
     "across it, joins its 8-neighbours that run the same way (within max_bend): a region is "
     "one straight stretch of structure", 0.01, 100},
    {"map_consistency", "min_cell_beams", At<kMc, &Mc::min_cell_beams>, "",
     "see region_cell (at least 3)", 1, 1e6},
    {"map_consistency", "min_cell_linearity", At<kMc, &Mc::min_cell_linearity>, "",
     "see region_cell: the ratio of the standard deviations along and across", 1, 1e3},
    {"map_consistency", "max_bend", At<kMc, &Mc::max_bend>, "rad",
     "see region_cell", 0, 1.6},
    {"map_consistency", "min_beams", At<kMc, &Mc::min_beams>, "",
     "a region is reported with at least this many contradicted endpoints...", 1, 1e9},
    {"map_consistency", "min_keyframes", At<kMc, &Mc::min_keyframes>, "",
     "...at least this many keyframes whose beams hit it and as many that saw through it, "
     "from at least two traversals...", 1, 1e6},
    {"map_consistency", "min_length", At<kMc, &Mc::min_length>, "m",
     "...spread at least this far along their main axis...", 0, 1e4},
    {"map_consistency", "min_elongation", At<kMc, &Mc::min_elongation>, "",
     "...and this many times farther than across it (4 standard deviations): a wall, not a "
     "person, a door or a pane of glass", 0, 1e4},
  });
  // clang-format on
}

}  // namespace slam2d
