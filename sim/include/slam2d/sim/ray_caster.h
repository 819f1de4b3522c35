// SPDX-License-Identifier: MIT
// Ray casting against a world's walls and pillars, accelerated by a uniform grid.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "slam2d/sim/world.h"

namespace slam2d::sim {

/// Casts rays against all walls (segments) and pillars (circles) of a world. Each primitive is
/// listed in every grid cell it overlaps; a ray walks the cells it crosses (Amanatides & Woo
/// 1987) and stops at the first cell whose exit lies beyond the nearest hit found so far, so
/// the cost grows with the range, not with the size of the world.
class RayCaster {
 public:
  /// `cell_size` in m (about the typical wall spacing works best).
  explicit RayCaster(const World& world, double cell_size = 1.0);

  /// Distance (m) from `origin` along the unit direction (cos angle, sin angle), world frame,
  /// to the first wall or pillar, or `max_range` when nothing is hit within it.
  double Cast(const Eigen::Vector2d& origin, double angle, double max_range) const;

 private:
  double HitSegment(std::uint32_t i, const Eigen::Vector2d& o, const Eigen::Vector2d& d) const;
  double HitCircle(std::uint32_t i, const Eigen::Vector2d& o, const Eigen::Vector2d& d) const;

  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
  Eigen::Vector2d origin_;  ///< lower-left corner of the grid
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  /// Cell c holds items_[start_[c] .. start_[c+1]); an item < circle_base_ is a segment index,
  /// otherwise circle index + circle_base_.
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;
  std::uint32_t circle_base_ = 0;
};

}  // namespace slam2d::sim
