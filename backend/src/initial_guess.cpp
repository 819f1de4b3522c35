// SPDX-License-Identifier: MIT
#include "slam2d/backend/initial_guess.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "slam2d/backend/lago.h"
#include "slam2d/backend/normal_equations.h"
#include "slam2d/backend/spanning_tree.h"
#include "slam2d/core/error.h"

namespace slam2d {

const char* ToString(InitialGuess guess) {
  switch (guess) {
    case InitialGuess::kGiven:
      return "file";
    case InitialGuess::kSpanningTree:
      return "spanning-tree";
    case InitialGuess::kLago:
      return "lago";
    case InitialGuess::kAuto:
      break;
  }
  return "auto";
}

InitialGuess ParseInitialGuess(std::string_view text) {
  for (InitialGuess g : {InitialGuess::kAuto, InitialGuess::kGiven, InitialGuess::kSpanningTree,
                         InitialGuess::kLago}) {
    if (text == ToString(g)) return g;
  }
  throw Error("'" + std::string(text) + "' is not auto, file, spanning-tree or lago");
}

double MaxHeadingResidual(const PoseGraph& graph) {
  double worst = 0.0;
  for (const Edge& e : graph.edges()) {
    const double r =
        graph.node(e.to).pose.theta() - graph.node(e.from).pose.theta() - e.measurement.theta();
    worst = std::max(worst, std::abs(NormalizeAngle(r)));
  }
  return worst;
}

namespace {

InitialGuessChoice Initialize(PoseGraph& graph, InitialGuess how, bool has_poses) {
  InitialGuessChoice c;
  c.used = how;
  switch (how) {
    case InitialGuess::kGiven:
      if (!has_poses) throw Error("the graph holds no poses to start from (edges only)");
      c.given_chi2 = Chi2(graph);
      return c;
    case InitialGuess::kSpanningTree:
      InitializeSpanningTree(graph);
      c.given_chi2 = Chi2(graph);
      return c;
    case InitialGuess::kLago:
      c.lago = InitializeLago(graph);
      c.lago_chi2 = Chi2(graph);
      return c;
    case InitialGuess::kAuto:
      break;
  }
  c.used = has_poses ? InitialGuess::kGiven : InitialGuess::kSpanningTree;
  if (!has_poses) InitializeSpanningTree(graph);
  c.given_chi2 = Chi2(graph);
  c.given_max_heading_residual = MaxHeadingResidual(graph);
  PoseGraph lago = graph;
  c.lago = InitializeLago(lago);
  c.lago_chi2 = Chi2(lago);
  if (c.lago_chi2 < c.given_chi2 || c.given_max_heading_residual > kPoorHeadingResidual) {
    graph = std::move(lago);
    c.used = InitialGuess::kLago;
  }
  return c;
}

}  // namespace

InitialGuessChoice InitializeGuess(PoseGraph& graph, InitialGuess how, bool has_poses) {
  const auto t0 = std::chrono::steady_clock::now();
  InitialGuessChoice c = Initialize(graph, how, has_poses);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

}  // namespace slam2d
