// SPDX-License-Identifier: MIT
// How many of a graph's loop closures are right, and how many true loops they found.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <vector>

#include "slam2d/core/pose_graph.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {

struct LoopClosureQualityOptions {
  // ---- Precision ----
  /// A closure is correct when its error against the truth is at most this in the directions
  /// it constrains (m) and at most max_rotation_error in heading (rad, 3 deg).
  double max_translation_error = 0.3;
  double max_rotation_error = 0.05235987755982988;
  /// A translation direction whose standard deviation (from the edge's information) exceeds
  /// this is unconstrained and left out of the error (m). The pipeline's partial corridor
  /// closures carry 100 m along the corridor (1e4 m^2, KeepObserved in
  /// pipeline/src/motion_model.cpp).
  double unconstrained_std = 1.0;
  /// A node's true pose is interpolated only between ground-truth poses at most this far
  /// apart (s); a node outside the ground truth (or in a wider gap) is not scored.
  double max_gap_s = 1.0;
  // ---- Recall ----
  /// Keyframe j revisits keyframe i < j when their true poses are at most revisit_radius
  /// apart (m, the pipeline's loop_closure.refine_radius), their true headings differ by at
  /// most revisit_max_angle (rad, 90 deg: the simulated scanner, like CARMEN's FLASER, sees
  /// 180 deg, so past 90 deg the two views share less than half their field of view), and the
  /// robot travelled at least min_path_distance between them (m, the pipeline's
  /// loop_closure.min_path_distance: anything closer is the recent chain, not a loop).
  double revisit_radius = 1.0;
  double revisit_max_angle = 1.5707963267948966;
  double min_path_distance = 4.0;
  /// A revisiting keyframe is recalled when a correct closure ends (its later node) within
  /// this many keyframes of it: the pipeline ties a traversal every few keyframes, not at
  /// every one (loop_closure.refine_stride 2, skip_after_closure 4).
  int recall_window = 2;
};

/// A closure that failed the test (errors in the constrained directions).
struct IncorrectClosure {
  NodeId from;
  NodeId to;
  double translation_error = 0.0;  ///< m, constrained directions only
  double rotation_error = 0.0;     ///< rad, absolute
  bool partial = false;            ///< has an unconstrained direction
};

/// Precision and recall of the loop closures (EdgeKind::kLoopClosure) of a graph whose nodes
/// carry timestamps, against a ground-truth trajectory. Ratios are 1 when their denominator
/// is 0 (nothing to score / nothing to find); the counts say which.
struct LoopClosureQuality {
  std::size_t closures = 0;            ///< loop-closure edges in the graph
  std::size_t scored = 0;              ///< of those, both nodes' stamps within the ground truth
  std::size_t correct = 0;             ///< of the scored, correct
  std::size_t partial = 0;             ///< of all closures, with an unconstrained direction
  std::size_t unscored = 0;            ///< closures - scored
  double precision = 1.0;              ///< correct / scored
  std::size_t revisit_keyframes = 0;   ///< keyframes that revisit an earlier one
  std::size_t recalled_keyframes = 0;  ///< of those, with a correct closure within the window
  double keyframe_recall = 1.0;        ///< recalled_keyframes / revisit_keyframes
  std::size_t revisits = 0;            ///< revisit segments
  std::size_t recalled_revisits = 0;   ///< of those, with at least one recalled keyframe
  double revisit_recall = 1.0;         ///< recalled_revisits / revisits
  std::vector<IncorrectClosure> incorrect;  ///< in edge order
};

/// Scores the loop closures of `graph` against `ground_truth` (poses looked up at the nodes'
/// timestamps with PoseLookup).
///
/// Precision. A closure's error is the back end's edge error at the true poses,
/// e = t2v(Z^-1 (G_from^-1 G_to)) (Grisetti et al. 2010, eq. 30), the frame its information
/// matrix refers to. Its translation information is marginalised over heading (the Schur
/// complement, = the inverse of the covariance's translation block); the components of e
/// along eigen-directions with standard deviation above unconstrained_std are dropped (the
/// closure is "partial"). Correct: |remaining translation error| <= max_translation_error and
/// |heading error| <= max_rotation_error. Closures with a node outside the ground truth (or
/// without a stamp) are counted as unscored.
///
/// Recall. Keyframes are the nodes with a true pose, in stamp order; the path length between
/// two is summed over the true keyframe poses in between. Keyframe j is revisiting when some
/// earlier keyframe i passes the three tests of the options (radius, heading, path); R(j) is
/// the set of such i. A revisit is a maximal run of consecutive revisiting keyframes in which
/// each R(j) shares a keyframe with the previous one's (the same earlier traversal). Keyframe
/// recall: revisiting keyframes with a correct closure whose later node lies within
/// +-recall_window keyframes. Revisit recall: revisits with at least one recalled keyframe.
LoopClosureQuality EvaluateLoopClosures(const PoseGraph& graph, const Trajectory& ground_truth,
                                        const LoopClosureQualityOptions& options = {});

/// One line: "104/105 correct (precision 0.990, 3 partial, 0 unscored), keyframe recall ...".
std::ostream& operator<<(std::ostream& os, const LoopClosureQuality& q);

}  // namespace slam2d
