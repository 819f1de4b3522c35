// SPDX-License-Identifier: MIT
// Absolute trajectory error and relative pose error against a ground-truth trajectory, with
// the definitions of evo_ape / evo_rpe (M. Grupp, github.com/MichaelGrupp/evo) in SE(2).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/error_statistics.h"

namespace slam2d {

/// An associated pair: index into the estimate, index into the ground truth.
struct PoseAssociation {
  std::size_t estimate = 0;
  std::size_t ground_truth = 0;
};

/// evo's `associate_trajectories`: for each stamp of the shorter trajectory the nearest stamp
/// of the longer one, kept when |dt| <= max_dt_s (evo's --t_max_diff, default 0.01 s). Stamps
/// need not be sorted. The result is ordered by ground-truth index.
std::vector<PoseAssociation> AssociateByTimestamp(const Trajectory& estimate,
                                                  const Trajectory& ground_truth, double max_dt_s);

struct AteOptions {
  bool align = true;       ///< rigid SE(2) alignment of the estimate first (evo_ape --align)
  double max_dt_s = 0.01;  ///< timestamp association tolerance, s
};

/// Absolute trajectory error (evo_ape, translation_part; rotation as evo's angle_deg).
struct AteResult {
  std::size_t estimate_poses = 0;
  std::size_t ground_truth_poses = 0;
  std::vector<PoseAssociation> pairs;
  Pose2 T_gt_est;                     ///< alignment applied (identity without --align)
  std::vector<double> translation_m;  ///< |t_gt_i - t(T * P_i)| per pair, m
  std::vector<double> rotation_deg;   ///< |angle(Q_i^-1 T P_i)| per pair, degrees
  ErrorStatistics translation;        ///< over translation_m
  ErrorStatistics rotation;           ///< over rotation_deg
};

/// Associates, aligns (Umeyama on the associated positions) and scores. Throws slam2d::Error
/// when fewer than 2 poses associate (naming the stamp ranges, to catch wrong files).
AteResult ComputeAte(const Trajectory& estimate, const Trajectory& ground_truth,
                     const AteOptions& options = {});

enum class DeltaUnit { kFrames, kMeters };

struct RpeOptions {
  double delta = 1.0;  ///< frames (an integer >= 1) or metres (> 0)
  DeltaUnit unit = DeltaUnit::kFrames;
  bool all_pairs = false;  ///< evo's --all_pairs
  double relative_delta_tolerance =
      0.1;  ///< kMeters with all_pairs: keep |path - delta| <= this * delta (evo's rel_delta_tol)
  double max_dt_s = 0.01;  ///< timestamp association tolerance, s
};

/// Relative pose error (evo_rpe): on the associated sequence (ordered by ground truth), index
/// pairs (i, j) chosen as evo does — kFrames: i = 0, d, 2d, ... paired with the next one
/// (all_pairs: every (i, i + d)); kMeters: the indices where the ground-truth path length since
/// the previous chosen index first reaches delta, consecutive ones paired (all_pairs: for every
/// i the j whose path length from i is closest to delta, kept within relative_delta_tolerance *
/// delta). E_ij = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j); errors |t(E_ij)| in m and |angle(E_ij)| in degrees.
struct RpeResult {
  std::vector<PoseAssociation> pairs;                            ///< the associated sequence
  std::vector<std::pair<std::size_t, std::size_t>> index_pairs;  ///< (i, j) into `pairs`
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
  ErrorStatistics translation;
  ErrorStatistics rotation;
};

/// Throws slam2d::Error on a bad delta or when fewer than 2 poses associate.
RpeResult ComputeRpe(const Trajectory& estimate, const Trajectory& ground_truth,
                     const RpeOptions& options = {});

}  // namespace slam2d
