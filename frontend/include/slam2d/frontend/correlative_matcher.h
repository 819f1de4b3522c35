// SPDX-License-Identifier: MIT
// Coarse-to-fine correlative scan matching for loop-closure verification under large drift:
// Olson 2009, "Real-time correlative scan matching" (multi-resolution lookup tables), with
// the branch-and-bound search of Hess et al. 2016 (Cartographer), Sec. V.
#pragma once

#include <cstddef>
#include <numbers>
#include <string>

#include "slam2d/core/pose2.h"
#include "slam2d/frontend/likelihood_grid.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

struct CorrelativeOptions {
  double linear_window = 2.0;  ///< m; x and y are searched within guess +- this
  double angular_window = 30.0 * std::numbers::pi / 180.0;  ///< rad, heading within guess +- this
  /// rad; 0 = the step that moves the farthest source point by one cell (Cartographer's rule).
  double angular_step = 0.0;
  double min_score = 0.1;     ///< best score below this: found = false
  double hit_distance = 0.1;  ///< m; a source point within this of a target point is a hit
  /// Ambiguity test (0 = off): after the best placement, the best one whose translation lies
  /// farther than this (m) from it, at any heading, is searched too; when it scores at least
  /// ambiguity_ratio of the best the match is `ambiguous` (a corridor, a row of identical
  /// doors: the scan fits in two places and the best of them may be the wrong one).
  double ambiguity_distance = 0.0;
  double ambiguity_ratio = 0.9;
};

struct CorrelativeResult {
  bool found = false;
  std::string message;  ///< why nothing was found
  /// Best pose on the search lattice (resolution, angular step); refine with ICP.
  Pose2 T_target_source;
  double score = 0.0;         ///< mean likelihood of the source points, in [0, 1]
  double hit_fraction = 0.0;  ///< fraction of source points within hit_distance of the target
  std::size_t evaluated = 0;  ///< candidate placements scored (all levels)
  /// With the ambiguity test: a placement beyond ambiguity_distance of the best scored at
  /// least ambiguity_ratio of it; `second` is the best such placement and `second_score` its
  /// score (0 when not ambiguous).
  bool ambiguous = false;
  Pose2 second;
  double second_score = 0.0;
};

/// Exhaustive-equivalent search of the window around `guess` (T_target_source) by branch and
/// bound over the grid's levels: returns the lattice pose with the highest score, and with
/// the ambiguity test the best lattice pose outside a disc around it (a second branch and
/// bound that skips the disc and prunes below ambiguity_ratio of the best score).
CorrelativeResult MatchCorrelative(const PointCloud2& source, const LikelihoodGrid& grid,
                                   const Pose2& guess, const CorrelativeOptions& options = {});

}  // namespace slam2d
