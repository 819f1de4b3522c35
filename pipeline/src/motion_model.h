// SPDX-License-Identifier: MIT
// Covariances of odometry and scan matches, and their fusion (internal to the pipeline).
#pragma once

#include <Eigen/Core>

#include "slam2d/core/pose2.h"
#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d::pipeline {

/// Covariance of an odometry increment T_prev_curr, in the frame of curr ([x, y, theta]).
Eigen::Matrix3d OdometryCovariance(const Pose2& delta, const OdometryNoise& noise);

/// Covariance of a scan match from its ICP information plus the model-error floor; a
/// singular information (degenerate direction) gives a very large variance there.
Eigen::Matrix3d MatchCovariance(const Eigen::Matrix3d& icp_information, const MatchNoiseFloor& floor);

/// Inverse of a symmetric positive semi-definite 3x3 matrix, regularised so it is definite.
Eigen::Matrix3d SafeInverse(const Eigen::Matrix3d& m);

/// Fuses an ICP pose with the odometry prediction `guess`, both T_world_robot, as one
/// Gauss-Newton step of the two-factor problem in guess's tangent space: the odometry holds
/// the directions ICP cannot observe (a corridor's axis) and ICP holds the rest.
Pose2 FuseWithOdometry(const Pose2& icp_pose, const Eigen::Matrix3d& icp_information,
                       const Pose2& guess, const Eigen::Matrix3d& odometry_information);

/// Removes from the ICP correction guess^-1 * icp the translation along `weak_axis` (a unit
/// vector in the robot frame), the direction a degenerate match does not observe.
Pose2 RemoveDegenerateMotion(const Pose2& guess, const Pose2& icp_pose, const Eigen::Vector2d& weak_axis);

/// Propagates the covariance of T_world_a to T_world_b = T_world_a * T_a_b, where the
/// increment has covariance `increment_cov` in frame b (first-order, world-frame Jacobians).
Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& cov_a, const Pose2& T_world_a,
                                    const Pose2& T_a_b, const Eigen::Matrix3d& increment_cov);

/// Chi-square of a loop-closure match against the graph's estimate. Both relative poses are
/// T_candidate_current; the residual guess^-1 * measured is in the current keyframe's frame,
/// the frame of the back end's edge error and of the match covariance `match_cov` (with its
/// inflation along a corridor's axis). The current pose's world-frame covariance
/// `current_cov_world` (times `state_scale`) is rotated into that frame by T_world_current.
double LoopClosureChi2(const Pose2& guess, const Pose2& measured, const Pose2& T_world_current,
                       const Eigen::Matrix3d& current_cov_world, double state_scale,
                       const Eigen::Matrix3d& match_cov);

/// Whether `measured` lies inside the correlative search's window around `guess` (both
/// T_candidate_current): translation within +-linear_window on each axis of the candidate's
/// frame (the search's grid) and heading within +-angular_window, wrapped.
bool InsideSearchWindow(const Pose2& guess, const Pose2& measured, double linear_window,
                        double angular_window);

/// Whether an ambiguous closure corrects the estimate by half its alias period or more. Its
/// scan fits in two places `alias` apart (the correlative search's best and second peaks,
/// any frame), and what it aliases with may repeat, in that direction or another (a row of
/// doors, a block of identical rooms): a correction that large is likelier one of the repeats
/// than the truth. Not ambiguous (`alias` zero): false.
bool BeyondHalfAliasPeriod(const Pose2& guess, const Pose2& measured, const Eigen::Vector2d& alias);

}  // namespace slam2d::pipeline
