// SPDX-License-Identifier: MIT
// Kümmerle et al. 2009 style relations sampled from a ground-truth trajectory.
#pragma once

#include <cstddef>
#include <vector>

#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/sim/random.h"

namespace slam2d::sim {

struct RelationSamplingOptions {
  /// Local relations: consecutive key scans, a new key scan every this much travel or turn.
  double local_spacing = 0.5;  ///< m
  double local_angle = 0.5;    ///< rad
  /// Loop relations: key scans closer than this in space ...
  double loop_max_distance = 2.0;  ///< m
  /// rad; ... and in heading. The default admits any heading: a 180-degree scanner driven
  /// both ways along a corridor still sees the same side walls.
  double loop_max_angle = 3.2;
  double loop_min_travel = 10.0;  ///< m; ... but this far apart along the path.
  /// At most one loop relation per key scan, each kept with this probability.
  double loop_keep_probability = 0.5;
};

/// Relations between key scans of `truth` (one pose per scan, at the scan's timestamp): the
/// relative pose truth[i]^-1 * truth[j] for (a) consecutive key scans (nearby pairs) and (b)
/// pairs of key scans that revisit the same place (loop closures, the nearest revisit of each
/// key scan, randomly thinned), like the published relations of Intel and ACES. Sorted by t1,
/// then t2; deterministic for a given rng state.
std::vector<Relation> SampleRelations(const Trajectory& truth,
                                      const RelationSamplingOptions& options, Rng& rng);

}  // namespace slam2d::sim
