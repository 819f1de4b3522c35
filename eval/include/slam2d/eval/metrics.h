// SPDX-License-Identifier: MIT
// The relations metric of Kümmerle et al. 2009 ("On measuring the accuracy of SLAM
// algorithms", Autonomous Robots 27(4)), defined as in Cartographer's
// compute_relations_metrics so the numbers compare with published tables.
#pragma once

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/error_statistics.h"

namespace slam2d {

/// Error of one relation.
struct RelationError {
  double t1 = 0.0;             ///< s
  double t2 = 0.0;             ///< s
  double translation_m = 0.0;  ///< |t(E)|, m
  double rotation_rad = 0.0;   ///< |angle(E)| in [0, pi], rad
};

/// E = (T_w_1^-1 T_w_2) * T_1_2*^-1, the estimated relative motion composed with the inverse of
/// the ground-truth one (Cartographer's ComputeError). Note that |t(E)| is not symmetric in
/// swapping the poses and inverting the relation; we keep Cartographer's order for comparability.
RelationError ComputeRelationError(const Pose2& T_w_1, const Pose2& T_w_2, const Pose2& T_1_2_gt);

struct RelationsMetricOptions {
  /// A relation stamp without an exact match is interpolated only between poses at most this
  /// far apart (s); beyond that it counts as outside. Default: no limit.
  double max_gap_s = std::numeric_limits<double>::infinity();
};

/// The relations metric over a whole relations file.
struct RelationsMetric {
  std::size_t count = 0;         ///< relations in the file
  std::size_t scored = 0;        ///< relations whose two poses were found (= errors.size())
  std::size_t outside = 0;       ///< relations skipped: a stamp outside the trajectory (or gap)
  std::size_t interpolated = 0;  ///< scored relations with at least one interpolated endpoint
  std::vector<RelationError> errors;         ///< per scored relation, in file order
  std::vector<std::size_t> outside_indices;  ///< indices into the relations of the skipped ones
  MeanStd translation_abs_m;                 ///< |t(E)|, m
  MeanStd translation_sq_m2;                 ///< |t(E)|^2, m^2
  MeanStd rotation_abs_deg;                  ///< |angle(E)|, degrees
  MeanStd rotation_sq_deg2;                  ///< angle(E)^2, degrees^2
};

/// Scores `estimate` (T_world_robot per stamp, any stamp order) against ground-truth
/// `relations`: for each relation the poses at t1 and t2 (exact match, else interpolation, see
/// PoseLookup), E as in ComputeRelationError, then mean +- sample std of |t|, |t|^2, |angle| and
/// angle^2 (degrees) over the scored relations. Relations with an endpoint outside the
/// trajectory are skipped and counted in `outside`; the caller decides whether that is fatal.
RelationsMetric ComputeRelationsMetric(const Trajectory& estimate,
                                       const std::vector<Relation>& relations,
                                       const RelationsMetricOptions& options = {});

/// The relations a trajectory itself implies between the given stamp pairs (exact matches or
/// interpolation); pairs outside the trajectory are left out. Scoring a trajectory against
/// relations generated from it gives zero error.
std::vector<Relation> RelationsFromTrajectory(
    const Trajectory& trajectory, const std::vector<std::pair<double, double>>& stamp_pairs);

}  // namespace slam2d
