// SPDX-License-Identifier: MIT
// Covariances of odometry and scan matches, and their fusion (internal to the pipeline).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d::pipeline {

/// Covariance of an odometry increment T_prev_curr, in the frame of curr ([x, y, theta]).
Eigen::Matrix3d OdometryCovariance(const Pose2& delta, const OdometryNoise& noise);

/// Covariance of a scan match from its ICP information plus the model-error floor; a
/// singular information (degenerate direction) gives a very large variance there.
Eigen::Matrix3d MatchCovariance(const Eigen::Matrix3d& icp_information,
                                const MatchNoiseFloor& floor);

/// Inverse of a symmetric positive semi-definite 3x3 matrix, regularised so it is definite.
Eigen::Matrix3d SafeInverse(const Eigen::Matrix3d& m);

/// Fuses an ICP pose with the odometry prediction `guess`, both T_world_robot, as one
/// Gauss-Newton step of the two-factor problem in guess's tangent space: the odometry holds
/// the directions ICP cannot observe (a corridor's axis) and ICP holds the rest.
Pose2 FuseWithOdometry(const Pose2& icp_pose, const Eigen::Matrix3d& icp_information,
                       const Pose2& guess, const Eigen::Matrix3d& odometry_information);

/// Removes from the ICP correction guess^-1 * icp the translation along `weak_axis` (a unit
/// vector in the robot frame), the direction a degenerate match does not observe.
Pose2 RemoveDegenerateMotion(const Pose2& guess, const Pose2& icp_pose,
                             const Eigen::Vector2d& weak_axis);

/// Keeps of a loop-closure match only what it observes: `measured` (T_candidate_current) takes
/// the estimate `guess`'s value along `unobserved` (a unit vector in the current keyframe's
/// frame: a corridor's axis, the direction between two placements of an ambiguous match),
/// and its covariance `cov` a 100 m sigma there.
void KeepObserved(const Pose2& guess, const Eigen::Vector2d& unobserved, Pose2& measured,
                  Eigen::Matrix3d& cov);

/// Propagates the covariance of T_world_a to T_world_b = T_world_a * T_a_b, where the
/// increment has covariance `increment_cov` in frame b (first-order, world-frame Jacobians).
Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& cov_a, const Pose2& T_world_a,
                                    const Pose2& T_a_b, const Eigen::Matrix3d& increment_cov);

/// The drift model's covariance of a chain edge measuring `delta` (its frame): independent
/// errors of sigma drift_translation_floor + drift_translation_rate * |translation| on x and y
/// and drift_rotation_floor + drift_rotation_rate * |angle| on the heading.
Eigen::Matrix3d DriftCovariance(const Pose2& delta, const LoopClosureOptions& options);

/// The largest eigenvalue of cov's position block (non-negative): the largest position variance.
double LargestPositionVariance(const Eigen::Matrix3d& cov);

/// sqrt(scale * largest eigenvalue of cov's position block): the largest position sigma.
double ScaledPositionSigma(const Eigen::Matrix3d& cov, double scale);

/// What the edge into node `T_world_to` (covariance `edge_cov`, in that node's frame, as the
/// back end's edge error) adds to the world-frame covariance of a later pose `T_world_last`
/// rigidly chained to it. Summed over the edges from node k to the last, it is the last
/// pose's covariance with node k held fixed (= PropagateCovariance along the chain from 0).
Eigen::Matrix3d ChainStepCovariance(const Pose2& T_world_to, const Pose2& T_world_last,
                                    const Eigen::Matrix3d& edge_cov);

/// The covariance each candidate keyframe in `candidates` is chi2-gated with against keyframe
/// `last`: `marginal` (last's world-frame marginal: its uncertainty relative to the first
/// keyframe), or, where its largest position sigma is smaller, last's covariance with the
/// candidate held fixed, summed along the keyframe chain (ChainStepCovariance) from the
/// keyframes' poses `pose(k)` and the covariances of the chain edges into them `edge_cov(k)`.
/// The chain is an upper bound on their relative uncertainty (other edges only shrink it);
/// the marginal is the tighter one for a candidate far back along the chain. The walk stops
/// where the chain's sigma reaches the marginal's, so it costs what the nearest candidates need.
std::vector<Eigen::Matrix3d> ChainGateCovariances(
    std::size_t last, const std::function<Pose2(std::size_t)>& pose,
    const std::function<Eigen::Matrix3d(std::size_t)>& edge_cov, const Eigen::Matrix3d& marginal,
    const std::vector<std::size_t>& candidates);

/// Chi-square of a loop-closure match against the graph's estimate. Both relative poses are
/// T_candidate_current; the residual guess^-1 * measured is in the current keyframe's frame,
/// the frame of the back end's edge error and of the match covariance `match_cov` (with its
/// inflation along a corridor's axis). The current pose's world-frame covariance
/// `current_cov_world` (times `state_scale`) is rotated into that frame by T_world_current.
double LoopClosureChi2(const Pose2& guess, const Pose2& measured, const Pose2& T_world_current,
                       const Eigen::Matrix3d& current_cov_world, double state_scale,
                       const Eigen::Matrix3d& match_cov);

/// Chi-square of a tracking match's correction of odometry's guess (both T_world_robot) in
/// the guess's frame, against the odometry increment's information (OdometryCovariance
/// inverted): how far odometry's own noise falls short of explaining the match.
double OdometryChi2(const Pose2& guess, const Pose2& match,
                    const Eigen::Matrix3d& odometry_information);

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
