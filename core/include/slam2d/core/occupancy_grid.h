// SPDX-License-Identifier: MIT
// Log-odds occupancy grid built by ray casting laser scans from known poses.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/pose2.h"

namespace slam2d {

/// The sensor-frame directions of a scan's beams, recomputed only when its beam count, first
/// angle or spacing changes (a log's scans share them).
class BeamDirections {
 public:
  void Update(const LaserScan& scan);
  /// Beam i's direction turned by the sensor's heading (c, s: its cosine and sine).
  Eigen::Vector2d Turned(std::size_t i, double c, double s) const {
    return {c * cos_[i] - s * sin_[i], s * cos_[i] + c * sin_[i]};
  }

 private:
  std::vector<double> cos_, sin_;
  double angle_min_ = 0.0, angle_increment_ = 0.0;
};

/// Inverse sensor model and limits. Log-odds l = ln(p / (1 - p)); a cell starts at l = 0
/// (p = 0.5, "unknown" until first observed) and is clamped to [clamp_min, clamp_max] so
/// that later observations can revise it (Thrun, Burgard, Fox, Probabilistic Robotics, 9.2).
struct OccupancyGridOptions {
  double resolution = 0.05;     ///< m per cell
  double log_odds_hit = 0.85;   ///< added to a beam's endpoint cell (p_hit = 0.70)
  double log_odds_miss = -0.4;  ///< added to each cell a beam passes through (p_miss = 0.40)
  double clamp_min = -2.0;      ///< lower log-odds bound (p = 0.12)
  double clamp_max = 3.5;       ///< upper log-odds bound (p = 0.97)
  double min_range = 0.0;       ///< m; shorter readings are ignored
  /// m; readings at or beyond this (or beyond the scan's own max_range) are "no return". 0 = none.
  double max_range = 0.0;
  /// m; how far a "no return" beam clears free space; it stops early at the first cell already
  /// believed occupied (l > 0), since a dropout in front of a wall must not erase the wall.
  /// Nothing is marked occupied. 0 = no clearing.
  double no_return_free_range = 5.0;
  /// Upper bound on the grid's memory, bytes; 0 = half of the machine's physical memory.
  std::size_t max_bytes = 0;
};

/// A laser scan with the pose to insert it at.
struct PosedScan {
  Pose2 T_world_robot;  ///< the sensor pose is T_world_robot * scan.sensor_offset
  LaserScan scan;
};

/// Axis-aligned world rectangle, m.
struct Bounds2d {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{0.0, 0.0};
};

/// A dense log-odds grid over a rectangle that grows (by reallocation, with a margin) to fit
/// each inserted scan; memory is proportional to the bounding box of what was mapped.
/// Each scan updates a cell at most once (Cartographer's rule): a cell hit by any beam of the
/// scan is updated as occupied, otherwise as free if a beam crossed it. Beams are traced
/// from the sensor cell to the endpoint cell with Bresenham's algorithm.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(const OccupancyGridOptions& options = {});
  /// Pre-sizes the grid to cover `bounds` (avoids reallocation while inserting).
  OccupancyGrid(const OccupancyGridOptions& options, const Bounds2d& bounds);

  /// Ray-casts one scan. Throws slam2d::Error on a non-finite pose or when growing past
  /// options.max_bytes (before allocating).
  void InsertScan(const Pose2& T_world_robot, const LaserScan& scan);

  /// The map in the nav_msgs/OccupancyGrid convention, cropped to the observed cells
  /// (plus `padding_cells`): 100 * p rounded, -1 where never observed. An empty grid gives a
  /// 1 x 1 unknown map at the world origin.
  MapImage ToMapImage(int padding_cells = 1) const;

  /// Log-odds of the cell containing world point `p` (0 outside the grid or unobserved).
  double LogOddsAt(const Eigen::Vector2d& p) const;
  /// True when the cell containing `p` was observed at least once.
  bool ObservedAt(const Eigen::Vector2d& p) const;

  int width() const { return width_; }
  int height() const { return height_; }
  /// World (x, y) of the lower-left corner of cell (0, 0), m.
  const Eigen::Vector2d& origin() const { return origin_; }
  std::size_t scansInserted() const { return scans_; }
  /// Bytes held by the cell arrays.
  std::size_t memoryBytes() const;
  const OccupancyGridOptions& options() const { return options_; }

 private:
  void EnsureCovers(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  void Reallocate(int cx0, int cy0, int w, int h);

  OccupancyGridOptions options_;
  Eigen::Vector2d origin_{0.0, 0.0};
  int width_ = 0;
  int height_ = 0;
  std::vector<float> log_odds_;       // row-major, row 0 at the smallest y
  std::vector<std::uint32_t> stamp_;   // 0 = never observed, else the last scan that touched it
  BeamDirections beams_;
  std::size_t scans_ = 0;
};

/// The bounding rectangle of everything the scans added to it would touch (sensor origins,
/// endpoints, and "no return" clearing up to no_return_free_range), one scan at a time.
class ScanBoundsBuilder {
 public:
  explicit ScanBoundsBuilder(const OccupancyGridOptions& options = {}) : options_(options) {}
  /// Throws slam2d::Error on a non-finite pose.
  void Add(const Pose2& T_world_robot, const LaserScan& scan);
  bool empty() const { return empty_; }
  /// Zero when empty.
  const Bounds2d& bounds() const { return bounds_; }

 private:
  OccupancyGridOptions options_;
  Bounds2d bounds_;
  bool empty_ = true;
  BeamDirections beams_;
};

/// The bounding rectangle of everything `scans` would touch under `options` (sensor origins,
/// endpoints, and "no return" clearing up to no_return_free_range).
Bounds2d ScanBounds(std::span<const PosedScan> scans, const OccupancyGridOptions& options = {});

/// Builds a grid from (pose, scan) pairs in order: bounds first, one allocation, then ray
/// casting. Throws slam2d::Error when the grid would need more than options.max_bytes.
OccupancyGrid BuildOccupancyGrid(std::span<const PosedScan> scans,
                                 const OccupancyGridOptions& options = {});

/// Bytes a grid of `width` x `height` cells needs (log-odds + observation stamp).
std::size_t OccupancyGridBytes(std::size_t width, std::size_t height);

}  // namespace slam2d
