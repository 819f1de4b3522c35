// SPDX-License-Identifier: MIT
// Log-odds occupancy grid kept in square tiles allocated on first touch.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/pose2.h"

namespace slam2d {

/// The log-odds values a grid has produced, each a float computed exactly as OccupancyGrid
/// computes it (l + hit clamped to clamp_max, l + miss clamped to clamp_min), numbered so that
/// a cell holds a 16-bit index and an update is a look-up of the index it leads to. Index 0 is
/// "never observed" (l = 0). A few hundred values arise in practice; more than 65,535 throws.
class LogOddsTable {
 public:
  explicit LogOddsTable(const OccupancyGridOptions& options);
  std::uint16_t AfterHit(std::uint16_t i) {
    if (after_hit_[i] == 0) after_hit_[i] = Intern(std::min(value_[i] + hit_, max_));
    return after_hit_[i];
  }
  std::uint16_t AfterMiss(std::uint16_t i) {
    if (after_miss_[i] == 0) after_miss_[i] = Intern(std::max(value_[i] + miss_, min_));
    return after_miss_[i];
  }
  float value(std::uint16_t i) const { return value_[i]; }
  /// 100 * p rounded (p = 1 - 1 / (1 + e^l)), -1 for index 0: OccupancyGrid::ToMapImage's.
  std::int8_t occupancy(std::uint16_t i) const { return occupancy_[i]; }
  std::size_t size() const { return value_.size(); }

 private:
  std::uint16_t Intern(float v);

  std::vector<float> value_;
  std::vector<std::int8_t> occupancy_;
  std::vector<std::uint16_t> after_hit_, after_miss_;  // 0 = not computed yet
  std::unordered_map<std::uint32_t, std::uint16_t> index_;  // a value's bits -> its index
  float hit_, miss_, min_, max_;
};

/// The ray casting of OccupancyGrid (the same cells and log-odds, bit for bit) with memory
/// proportional to the area seen instead of its bounding box: the cells live in 64 x 64 tiles
/// allocated when a beam first touches them, each cell a LogOddsTable index (2 bytes), each
/// tile one bit per cell for "already updated by the current scan" (Cartographer's rule of
/// one update per cell and scan, as OccupancyGrid).
class TiledOccupancyGrid {
 public:
  static constexpr int kTileBits = 6;
  static constexpr int kTileSize = 1 << kTileBits;  ///< cells per tile side

  /// A grid without bounds: cell (0, 0) has its lower-left corner at the world origin.
  explicit TiledOccupancyGrid(const OccupancyGridOptions& options = {});
  /// Cells laid out, and beams clamped, as those of an OccupancyGrid pre-sized to `bounds`
  /// (as BuildOccupancyGrid sizes it), so that both give the same map for scans inside them.
  TiledOccupancyGrid(const OccupancyGridOptions& options, const Bounds2d& bounds);
  ~TiledOccupancyGrid();
  TiledOccupancyGrid(TiledOccupancyGrid&&) noexcept;
  TiledOccupancyGrid& operator=(TiledOccupancyGrid&&) noexcept;

  /// Ray-casts one scan. Throws slam2d::Error on a non-finite pose, a beam ending more than
  /// 1e9 cells out, or tiles beyond options.max_bytes (before allocating).
  void InsertScan(const Pose2& T_world_robot, const LaserScan& scan);

  /// The map cropped to the observed cells plus `padding_cells`, row by row, as
  /// OccupancyGrid::ToMapImage gives it (an empty grid: 1 x 1 unknown at the origin). The rows
  /// read this grid, which must outlive them and not change meanwhile.
  MapRows Rows(int padding_cells = 1) const;
  /// Rows() as one dense image.
  MapImage ToMapImage(int padding_cells = 1) const;

  /// Log-odds of the cell containing world point `p` (0 where unobserved).
  double LogOddsAt(const Eigen::Vector2d& p) const;
  bool ObservedAt(const Eigen::Vector2d& p) const;

  /// World (x, y) of the lower-left corner of cell (0, 0), m.
  const Eigen::Vector2d& origin() const { return origin_; }
  std::size_t scansInserted() const { return scans_; }
  std::size_t tilesAllocated() const { return tile_count_; }
  std::size_t distinctLogOdds() const { return table_.size(); }
  /// Bytes held by the tiles, their directory and the value table.
  std::size_t memoryBytes() const;
  const OccupancyGridOptions& options() const { return options_; }

 private:
  struct Tile;
  struct Box {
    int x0, y0, x1, y1;  // inclusive cell indices
  };
  Tile& TileAt(int x, int y);
  const Tile* FindTile(int x, int y) const;
  std::uint16_t CellAt(const Eigen::Vector2d& p) const;
  void GrowDirectory(int tx, int ty);
  void Hit(int x, int y);
  void TraceFree(int sx, int sy, int ex, int ey, bool no_return);
  /// The cell beam `i` of the current scan reaches after `len` m.
  void EndCell(double px, double py, int* ex, int* ey) const;
  bool ObservedBox(Box* box) const;

  OccupancyGridOptions options_;
  LogOddsTable table_;
  Eigen::Vector2d origin_{0.0, 0.0};
  bool clamped_ = false;
  int width_ = 0, height_ = 0;  // the clamp rectangle, when clamped_
  // Tile directory: tiles_[(ty - ty0_) * tiles_x_ + (tx - tx0_)], null until touched.
  std::vector<std::unique_ptr<Tile>> tiles_;
  int tx0_ = 0, ty0_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  std::size_t tile_count_ = 0;
  std::size_t byte_limit_ = 0;
  BeamDirections beams_;
  std::size_t scans_ = 0;
  Tile* cached_ = nullptr;  // the tile of the last cell touched, with its tile indices
  int cached_tx_ = 0, cached_ty_ = 0;
};

/// Builds a tiled grid from (pose, scan) pairs in order, laid out as BuildOccupancyGrid's.
TiledOccupancyGrid BuildTiledOccupancyGrid(std::span<const PosedScan> scans,
                                           const OccupancyGridOptions& options = {});

}  // namespace slam2d
