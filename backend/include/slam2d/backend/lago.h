// SPDX-License-Identifier: MIT
// LAGO: an initial guess for planar pose graphs from two linear least-squares problems.
#pragma once

#include "slam2d/core/pose_graph.h"

namespace slam2d {

struct LagoSummary {
  int wrapped_edges = 0;  ///< edges whose heading measurement was shifted by 2 pi k, k != 0
  int wrap_rounds = 0;    ///< heading solves until the wraps settled (step 1)
  double heading_s = 0.0, position_s = 0.0;  ///< time of the two solves (s)
};

/// Carlone, Aragues, Castellanos, Bona, "A fast and accurate approximation for planar pose
/// graph optimization", IJRR 33(7), 2014 (LAGO), in its two linear steps:
/// 1. Headings: along a breadth-first spanning forest (detail::BreadthFirstForest, odometry
///    first) the measured heading changes are summed without wrapping; every edge's
///    measurement dtheta_ij is then shifted by the 2 pi k_ij that brings it closest to the
///    forest's heading difference, k_ij = round((th_j - th_i - dtheta_ij) / 2 pi) (0 on the
///    forest's own edges), and the headings solve
///      min sum_ij w_ij (th_j - th_i - dtheta_ij - 2 pi k_ij)^2,  w_ij = 1 / (Omega_ij^-1)_33.
///    The k_ij are then taken again from the solution's headings, and the headings solved
///    again, until the k_ij no longer change (at most 10 solves of one factorisation), a
///    guard against forest paths long enough for their summed noise to reach pi; on the
///    shared graphs and the generated ones the first solve's wraps already are a fixed point.
/// 2. Positions, with the headings held: min sum_ij |R(th_i)^T (t_j - t_i) - dt_ij|^2 weighted
///    by the translation block of Omega_ij (the information of dt_ij given the heading).
/// Both are sparse linear systems (CHOLMOD). The roots of the forest (the fixed nodes, or the
/// first node, and the first node of every component they do not reach) keep their poses;
/// every other pose is overwritten. Throws slam2d::Error when a system is singular.
LagoSummary InitializeLago(PoseGraph& graph);

}  // namespace slam2d
