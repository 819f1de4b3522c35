// SPDX-License-Identifier: MIT
// LAGO: an initial guess for planar pose graphs from two linear least-squares problems.
#pragma once

#include "slam2d/core/pose_graph.h"

namespace slam2d {

struct LagoSummary {
  int wrapped_edges = 0;  ///< edges whose heading measurement was shifted by 2 pi k, k != 0
  int wrap_rounds = 0;    ///< heading solves until the wraps settled (step 1)
  double heading_s = 0.0, position_s = 0.0;  ///< time of steps 0-1 and of step 2 (s)
};

/// Carlone, Aragues, Castellanos, Bona, "A fast and accurate approximation for planar pose
/// graph optimization", IJRR 33(7), 2014 (LAGO), in its two linear steps, with the headings
/// for the wraps taken from the chordal relaxation:
/// 0. Headings without wraps: each rotation relaxed to a free vector z_i (cos, sin) and
///      min sum_ij w_ij |z_j - R(dtheta_ij) z_i|^2,  w_ij = 1 / (Omega_ij^-1)_33,
///    a linear problem (Carlone et al., ICRA 2015, in 3-D); th_i = atan2(z_i). LAGO proper
///    sums the measurements along a spanning tree, whose paths' noise reaches pi on large or
///    noisy graphs (a generated 30,000-pose world, or 3,000 poses at 0.2 rad per edge) and then
///    leaves a whole turn in some loops; the relaxation weighs every loop in.
/// 1. Headings: every edge's measurement dtheta_ij is shifted by the 2 pi k_ij that brings it
///    closest to those headings' difference, k_ij = round((th_j - th_i - dtheta_ij) / 2 pi),
///    and the headings solve
///      min sum_ij w_ij (th_j - th_i - dtheta_ij - 2 pi k_ij)^2.
///    The k_ij are then taken again from the solution's headings, and the headings solved
///    again, until the k_ij no longer change (at most 10 solves of one factorisation).
/// 2. Positions, with the headings held: min sum_ij |R(th_i)^T (t_j - t_i) - dt_ij|^2 weighted
///    by the translation block of Omega_ij (the information of dt_ij given the heading).
/// All are sparse linear systems (CHOLMOD). The roots of a breadth-first spanning forest (the
/// fixed nodes, or the first node, and the first node of every component they do not reach)
/// keep their poses; every other pose is overwritten. Throws slam2d::Error when a system is singular.
LagoSummary InitializeLago(PoseGraph& graph);

}  // namespace slam2d
