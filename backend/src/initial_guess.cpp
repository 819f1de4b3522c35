// SPDX-License-Identifier: MIT
#include "slam2d/backend/initial_guess.h"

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

InitialGuessChoice InitializeGuess(PoseGraph& graph, InitialGuess how, bool has_poses) {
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
      c.wrapped_edges = InitializeLago(graph).wrapped_edges;
      c.lago_chi2 = Chi2(graph);
      return c;
    case InitialGuess::kAuto:
      break;
  }
  c.used = has_poses ? InitialGuess::kGiven : InitialGuess::kSpanningTree;
  if (!has_poses) InitializeSpanningTree(graph);
  c.given_chi2 = Chi2(graph);
  PoseGraph lago = graph;
  c.wrapped_edges = InitializeLago(lago).wrapped_edges;
  c.lago_chi2 = Chi2(lago);
  if (c.lago_chi2 < c.given_chi2) {
    graph = std::move(lago);
    c.used = InitialGuess::kLago;
  }
  return c;
}

}  // namespace slam2d
