// SPDX-License-Identifier: MIT
// The initial guess of a pose-graph optimisation: the given poses, a spanning tree or LAGO.
#pragma once

#include <string_view>

#include "slam2d/backend/lago.h"
#include "slam2d/core/pose_graph.h"

namespace slam2d {

/// kGiven: the poses as they are (a file's vertices); kSpanningTree: InitializeSpanningTree;
/// kLago: InitializeLago; kAuto: see InitializeGuess.
enum class InitialGuess { kAuto, kGiven, kSpanningTree, kLago };

/// "auto", "file", "spanning-tree" or "lago".
const char* ToString(InitialGuess guess);
/// The inverse of ToString; throws slam2d::Error naming the choices on anything else.
InitialGuess ParseInitialGuess(std::string_view text);

struct InitialGuessChoice {
  InitialGuess used = InitialGuess::kGiven;
  double given_chi2 = 0.0;  ///< chi2 of the given poses (kAuto: or of the spanning tree)
  /// max over edges of |wrap(th_j - th_i - dtheta_ij)| at the given poses (rad)
  double given_max_heading_residual = 0.0;
  double lago_chi2 = 0.0;  ///< chi2 of LAGO's guess (kAuto and kLago only)
  LagoSummary lago;        ///< kAuto and kLago: wrapped edges, time of the two solves
  double seconds = 0.0;    ///< time to build and score the guesses
};

/// Largest heading residual |wrap(th_j - th_i - dtheta_ij)| over the edges at the current
/// poses (rad, in [0, pi]).
double MaxHeadingResidual(const PoseGraph& graph);

/// Above this heading residual (rad) on any edge, kAuto calls a given guess poor.
inline constexpr double kPoorHeadingResidual = 1.5707963267948966;

/// Sets the graph's initial guess. `has_poses`: the poses hold a guess (a file's vertices);
/// without one, kGiven is an error and kAuto starts from the spanning tree.
/// kAuto keeps the given poses (without them, the spanning tree) only when both
///   - their chi2 is no higher than LAGO's guess's, and
///   - no edge's heading residual exceeds kPoorHeadingResidual (a quarter turn);
/// otherwise it starts from LAGO. Why both: a guess whose headings wrap wrongly around a loop
/// leaves loop edges with heading errors of whole radians, which Gauss-Newton's linearisation
/// cannot undo (the odometry guesses of the shared graphs: up to 2.2 rad on Carlone's INTEL,
/// 1.9 on city10000; at LAGO's guess and at the optima, below 0.2), yet its chi2 can still be
/// lower than LAGO's, whose positions ignore the headings' uncertainty (INTEL: 5.1e6 for the
/// odometry, 2.1e8 for LAGO; GN needs 8 iterations from the first, 4 from the second). A guess
/// near the optimum (an earlier solution) has small heading residuals and a chi2 below
/// LAGO's, and is kept. LAGO costs two sparse linear solves, less than a GN iteration.
InitialGuessChoice InitializeGuess(PoseGraph& graph, InitialGuess how, bool has_poses);

}  // namespace slam2d
