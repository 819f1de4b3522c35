// SPDX-License-Identifier: MIT
// A finished occupancy map and its ROS map_server files (PGM + YAML).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace slam2d {

/// Occupancy map in the nav_msgs/OccupancyGrid convention: cells row-major, row 0 at the
/// bottom (smallest world y), value -1 unknown, 0 free ... 100 occupied.
struct MapImage {
  double resolution = 0.05;  ///< m per cell
  Eigen::Vector2d origin =
      Eigen::Vector2d::Zero();     ///< world (x, y) of the lower-left corner of cell (0, 0), m
  int width = 0;                   ///< cells along x
  int height = 0;                  ///< cells along y
  std::vector<std::int8_t> cells;  ///< width * height values

  std::int8_t at(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * width + col];
  }
};

/// A map handed over one row at a time, in MapImage's convention (row 0 at the smallest y,
/// -1 unknown, 0 free ... 100 occupied), so that its writers need not hold all its cells.
struct MapRows {
  double resolution = 0.05;  ///< m per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower-left corner of cell (0, 0), m
  int width = 0;
  int height = 0;
  /// Writes row `row`'s `width` values to `out`.
  std::function<void(int row, std::int8_t* out)> fill;
};

/// The rows of `map`, which must outlive them. Throws slam2d::Error when its size does not
/// match its cells.
MapRows RowsOf(const MapImage& map);

/// Thresholds and mode written to the YAML (ROS map_server / nav2 defaults).
struct MapYamlOptions {
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

/// Writes `prefix`.pgm (binary P5; occupied 0, free 254, unknown 205; top row first) and
/// `prefix`.yaml (image, resolution, origin, negate, occupied_thresh, free_thresh, mode:
/// trinary), each atomically.
void WriteMapPgmYaml(const std::string& prefix, const MapImage& map,
                     const MapYamlOptions& options = {});
/// The same files from a map handed over row by row: the PGM is streamed to disk a row at a
/// time, top row first.
void WriteMapPgmYaml(const std::string& prefix, const MapRows& map,
                     const MapYamlOptions& options = {});

/// Reads a map_server YAML (any YAML: flow or block lists, quotes, comments; keys other than
/// image, resolution, origin, negate, occupied_thresh, free_thresh and mode are ignored) and
/// the PGM or PNG image it names, interpreted as nav2's map_io does (trinary, scale or raw
/// mode with the file's thresholds). Throws ParseError naming the file and line on bad input.
MapImage ReadMapYaml(const std::string& yaml_path);

}  // namespace slam2d
