// SPDX-License-Identifier: MIT
// Noisy wheel odometry: the odometry motion model of Thrun, Burgard, Fox, Probabilistic
// Robotics (2005), sec. 5.4, Table 5.6 (sample_motion_model_odometry).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/sim/random.h"

namespace slam2d::sim {

/// The four alphas of Table 5.6 plus systematic scale errors (an uncalibrated wheel radius
/// and wheel base), which make drift grow as on a real robot rather than averaging out.
struct OdometryNoise {
  double alpha1 = 0.002;            ///< rad^2 / rad^2: rotation noise from rotation
  double alpha2 = 0.0005;           ///< rad^2 / m^2: rotation noise from translation
  double alpha3 = 0.005;            ///< m^2 / m^2: translation noise from translation
  double alpha4 = 0.0005;           ///< m^2 / rad^2: translation noise from rotation
  double translation_scale = 1.01;  ///< odometry reports this times the true distance
  double rotation_scale = 0.99;     ///< odometry reports this times the true rotation
};

/// The motion between two poses in Table 5.6's parameters: (rot1, trans, rot2), rad, m, rad.
/// rot1 = 0 for a motion shorter than 1e-9 m (a turn on the spot).
Eigen::Vector3d OdometryDecompose(const Pose2& from, const Pose2& to);
/// Inverse of OdometryDecompose: the relative pose T_from_to of (rot1, trans, rot2).
Pose2 OdometryCompose(const Eigen::Vector3d& rot1_trans_rot2);

/// One draw of the noisy measured motion for the true motion `u` = (rot1, trans, rot2):
/// rot1' = s_r rot1 + N(0, a1 rot1^2 + a2 trans^2), trans' = s_t trans + N(0, a3 trans^2 +
/// a4 (rot1^2 + rot2^2)), rot2' = s_r rot2 + N(0, a1 rot2^2 + a2 trans^2).
Eigen::Vector3d SampleOdometryMotion(const Eigen::Vector3d& u, const OdometryNoise& noise,
                                     Rng& rng);

/// Odometry poses for a ground-truth trajectory: the first is `odom_start`, then each true step
/// truth[k-1] -> truth[k] is decomposed, corrupted by SampleOdometryMotion and accumulated.
std::vector<Pose2> SimulateOdometry(const Trajectory& truth, const OdometryNoise& noise, Rng& rng,
                                    const Pose2& odom_start = Pose2::Identity());

}  // namespace slam2d::sim
