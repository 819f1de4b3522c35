// SPDX-License-Identifier: MIT
// A simulated planar lidar: ray casting plus the error sources of a real scanner.
#pragma once

#include <cstddef>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/sim/random.h"
#include "slam2d/sim/ray_caster.h"

namespace slam2d::sim {

/// Scanner model. Beam i has bearing angle_min + i * angle_increment in the sensor frame
/// (radians, counter-clockwise, 0 = straight ahead).
struct LidarOptions {
  std::size_t beams = 181;                                  ///< readings per scan
  double angle_min = -1.5707963267948966;                   ///< rad, bearing of beam 0 (-fov/2)
  double angle_increment = 3.14159265358979323846 / 180.0;  ///< rad between beams
  double max_range = 30.0;            ///< m; "no return" is stored exactly here
  double min_range = 0.05;            ///< m; closer surfaces read as no return
  double range_sigma = 0.01;          ///< m, Gaussian range noise (1 sigma)
  double dropout_probability = 0.01;  ///< per beam: no return although a wall is in range
  double spurious_probability =
      0.0005;                        ///< per beam: a random short return in [min_range, true range)
  double people_per_scan = 0.05;     ///< expected people (discs) crossing the view per scan
  double person_radius = 0.2;        ///< m
  double person_max_distance = 6.0;  ///< m, people appear within this distance
  /// A person walking with the robot (an operator beside it, as in ACES's corridors): on
  /// every scan a disc of person_radius at follower_offset in the sensor frame, moved by
  /// N(0, follower_jitter^2) per axis. The one thing in a long corridor that fixes the motion
  /// along it, and it fixes it to none.
  bool follower = false;
  Eigen::Vector2d follower_offset{1.2, 1.0};  ///< m, sensor frame (x ahead, y left)
  double follower_jitter = 0.03;              ///< m
  double range_resolution =
      0.01;  ///< m; readings are rounded to this, as a SICK LMS in cm mode (0 = none)
};

/// Scanner options in the FLASER convention that CarmenReader assumes: a 180 degree front
/// scanner, beam i at -pi/2 + i * increment with increment = pi/(n-1) for odd n, pi/n for even n.
LidarOptions FlaserLidar(std::size_t beams, double max_range = 30.0);

/// One scan taken from the sensor pose `T_world_sensor`. True ranges come from `caster`; then,
/// per beam, in this order: a person (a disc standing at a random spot within the field of
/// view, drawn per scan, or the follower) may occlude it; with `dropout_probability` it reads no
/// return; with `spurious_probability` a random short return; otherwise true range + N(0,
/// range_sigma^2), kept within [min_range, max_range - 2 cm] so that a real return never reads as
/// "no return". Beams whose true range is >= max_range (or < min_range) read exactly max_range.
std::vector<float> SimulateScan(const RayCaster& caster, const Pose2& T_world_sensor,
                                const LidarOptions& options, Rng& rng);

}  // namespace slam2d::sim
