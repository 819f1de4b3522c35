// SPDX-License-Identifier: MIT
// How well an occupancy map agrees with a ground-truth raster of the same world.
#pragma once

#include <cstddef>
#include <iosfwd>

#include "slam2d/core/map_image.h"

namespace slam2d {

struct MapQualityOptions {
  /// A cell (0..100) is occupied when >= occupied_thresh * 100 and free when
  /// <= free_thresh * 100 (nav2 map_saver's rule); -1 and values between are unknown.
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  /// Occupied cells match when a counterpart lies within this many cells (chessboard
  /// distance, in cells of the map being searched).
  int tolerance_cells = 1;
};

/// Agreement of a map with ground truth. Cells are compared through world coordinates
/// (each cell's centre is looked up in the other map), so origins, extents and
/// resolutions may differ.
struct MapQuality {
  /// Of the map's occupied cells, the fraction with a ground-truth occupied cell within
  /// the tolerance (1 when the map has none).
  double precision = 0.0;
  /// Of the ground truth's occupied cells, the fraction with a map occupied cell within
  /// the tolerance (1 when the ground truth has none). Walls never seen count as missed.
  double recall = 0.0;
  /// Recall over the ground-truth occupied cells the map observed at all (a known map cell
  /// within the tolerance): walls the robot never saw do not count as missed.
  double recall_observed = 0.0;
  /// Of the map's free cells, the fraction whose ground-truth cell is free (1 when none).
  double free_correct = 0.0;
  std::size_t map_occupied = 0;
  std::size_t map_free = 0;
  std::size_t gt_occupied = 0;
  std::size_t gt_occupied_observed = 0;  ///< of those, with a known map cell within the tolerance
  std::size_t true_positives = 0;        ///< map occupied cells matched in the ground truth
  std::size_t gt_matched = 0;            ///< ground-truth occupied cells matched in the map
  std::size_t free_matched = 0;          ///< map free cells free in the ground truth
};

/// Compares `map` with ground truth `gt` (e.g. a simulator's raster). Throws slam2d::Error on
/// inconsistent maps (cells vs size, non-positive resolution) or a negative tolerance.
MapQuality CompareMaps(const MapImage& map, const MapImage& gt,
                       const MapQualityOptions& options = {});

std::ostream& operator<<(std::ostream& os, const MapQuality& q);

}  // namespace slam2d
