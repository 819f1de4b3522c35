// SPDX-License-Identifier: MIT
// The initial guess of a pose-graph optimisation: the given poses, a spanning tree or LAGO.
#pragma once

#include <string_view>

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
  double lago_chi2 = 0.0;   ///< chi2 of LAGO's guess (kAuto and kLago only)
  int wrapped_edges = 0;    ///< LAGO: edges whose heading was shifted by 2 pi k
};

/// Sets the graph's initial guess. `has_poses`: the poses hold a guess (a file's vertices);
/// without one, kGiven is an error and kAuto starts from the spanning tree.
/// kAuto: the lower-chi2 of two guesses, the given poses (or, without them, the spanning
/// tree) and LAGO's; ties keep the given one. LAGO costs two sparse linear solves (less than
/// a Gauss-Newton iteration), and a poor guess shows in its chi2: a guess whose headings
/// wrap wrongly around loops leaves loop edges with errors of whole radians (chi2 1e6-1e9 on
/// the odometry guesses of the shared graphs, against 1e2-1e4 for LAGO's), while a guess near
/// the optimum (an earlier solution) has a lower chi2 than LAGO's and is kept.
InitialGuessChoice InitializeGuess(PoseGraph& graph, InitialGuess how, bool has_poses);

}  // namespace slam2d
