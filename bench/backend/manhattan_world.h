// SPDX-License-Identifier: MIT
// Generated Manhattan-world pose graphs of any size, built as city10000 is: a robot on a grid
// of streets, 1-m steps, noisy odometry, loop closures to earlier visits of the same place.
#pragma once

#include <cstdint>
#include <vector>

#include "slam2d/core/pose_graph.h"

namespace slam2d::bench {

struct ManhattanOptions {
  int poses = 10000;
  /// Grid of `side` x `side` places 1 m apart; 0: the side that gives `visits_per_place`.
  int side = 0;
  double visits_per_place = 7.0;  ///< about 7, as in city10000
  double turn_probability = 0.3;  ///< at each step, turn left or right (half each)
  /// On arriving at a place visited before, a loop closure to one earlier visit (chosen
  /// uniformly among at most `max_recent_visits` latest ones) with this probability: bounded
  /// revisits, about 0.25 closures per pose as city10000 (20,687 edges for 10,000 poses).
  double closure_probability = 0.3;
  int max_recent_visits = 8;
  /// Measurement noise (standard deviations; the information is their inverse squares), as
  /// city10000's 50, 50, 100.
  double sigma_xy = 0.141421356;
  double sigma_theta = 0.1;
  std::uint32_t seed = 1;
};

struct ManhattanGraph {
  PoseGraph graph;           ///< poses: the odometry composed from node 0 (the usual guess)
  std::vector<Pose2> truth;  ///< the true poses, by node index
};

/// The grid's robot walk, its odometry and loop-closure edges. Node 0 is at the origin.
ManhattanGraph MakeManhattanWorld(const ManhattanOptions& options);

}  // namespace slam2d::bench
