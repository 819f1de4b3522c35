// SPDX-License-Identifier: MIT
// The multi-resolution likelihood field a correlative match searches: Olson 2009,
// "Real-time correlative scan matching" (lookup tables), with the per-level maxima that bound
// the branch and bound of Hess et al. 2016 (Cartographer), Sec. V.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

struct LikelihoodGridOptions {
  double resolution = 0.05;    ///< m, edge of a fine cell
  double sigma = 0.1;          ///< m, std of the Gaussian around each target point
  double cutoff_sigmas = 3.0;  ///< likelihood is 0 farther than this many sigma from any point
  /// Number of resolution levels; level h stores, per fine cell, the maximum over the
  /// 2^h x 2^h fine cells starting there, an upper bound of any finer placement.
  int levels = 6;
  double max_extent = 200.0;  ///< m; a larger target bounding box is an Error (bounded memory)
};

/// Likelihood field of a target point set (target frame) at several resolutions. Value of
/// fine cell c: round(255 * exp(-d^2 / (2 sigma^2))), d = distance from the cell centre to the
/// nearest target point. Built once per target and shared by any number of matches.
struct LikelihoodGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< m, lower corner of cell (0, 0)
  double resolution = 0.05;
  double sigma = 0.1;
  int width = 0, height = 0;
  std::vector<std::vector<std::uint8_t>> levels;  ///< levels[h][y * width + x]

  bool empty() const { return levels.empty(); }
  /// Value at level h of cell (x, y); 0 outside the grid.
  std::uint8_t At(int h, int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return 0;
    return levels[static_cast<std::size_t>(h)]
                 [static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(x)];
  }
};

/// Builds the grid (throws Error on non-finite points, bad options or a too large extent).
/// An empty target gives an empty grid.
LikelihoodGrid BuildLikelihoodGrid(const PointCloud2& target,
                                   const LikelihoodGridOptions& options = {});

}  // namespace slam2d
