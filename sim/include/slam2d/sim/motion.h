// SPDX-License-Identifier: MIT
// A differential-drive robot driving a waypoint tour with speed and turn-rate limits.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/core/trajectory.h"

namespace slam2d::sim {

struct MotionOptions {
  double rate_hz = 10.0;             ///< output poses per second (the lidar rate)
  int substeps = 10;                 ///< integration steps per output period
  double max_speed = 0.5;            ///< m/s
  double max_accel = 0.4;            ///< m/s^2 (also braking)
  double max_turn_rate = 0.7;        ///< rad/s
  double max_turn_accel = 1.5;       ///< rad/s^2
  double heading_gain = 2.0;         ///< 1/s: commanded turn rate = gain * heading error
  double turn_in_place_angle = 0.6;  ///< rad; above this heading error the robot stops and turns
  double waypoint_tolerance = 0.3;   ///< m; a waypoint counts as reached within this distance
  double initial_wait = 1.0;         ///< s standing still before moving (as a real log starts)
  double max_duration = 7200.0;      ///< s; a tour that takes longer is an error (stuck robot)
};

/// Drives from `start` through `waypoints` in order and stops at the last one. A unicycle
/// controller steers at the current waypoint: turn rate gain * heading error, linear speed
/// max_speed * (1 - |error| / turn_in_place_angle) (0 above it, so sharp corners are turned
/// on the spot), braking to stop at the last waypoint; speed and turn rate change at most at
/// max_accel / max_turn_accel. Integration is exact for constant (v, w) over each substep.
/// Returns the ground-truth pose every 1/rate_hz s, stamps in s from 0 (the first pose is
/// `start`), until the robot has stopped at the last waypoint.
Trajectory FollowWaypoints(const Pose2& start, const std::vector<Eigen::Vector2d>& waypoints,
                           const MotionOptions& options = {});

}  // namespace slam2d::sim
