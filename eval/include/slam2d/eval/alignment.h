// SPDX-License-Identifier: MIT
// Least-squares rigid alignment of two 2-D point sets (Horn 1987 / Umeyama 1991, no scale).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {

/// The rigid motion T_ref_src minimising sum_i |ref_i - T * src_i|^2 (Umeyama 1991, eq. 40-42
/// with c = 1): centroids mu, cross-covariance S = sum (ref_i - mu_ref)(src_i - mu_src)^T,
/// R = U diag(1, det(U V^T)) V^T from S = U D V^T, t = mu_ref - R mu_src. In 2-D that rotation
/// has the closed form theta = atan2(S21 - S12, S11 + S22) (Horn), which is what is computed.
/// This is what `evo_ape --align` does, restricted to the plane. Throws slam2d::Error when the
/// sizes differ or fewer than 2 pairs are given; for coincident points the rotation is the
/// identity.
Pose2 AlignRigid2D(const std::vector<Eigen::Vector2d>& src,
                   const std::vector<Eigen::Vector2d>& ref);

/// T * pose for every pose of the trajectory (stamps unchanged).
Trajectory TransformTrajectory(const Pose2& T, const Trajectory& trajectory);

}  // namespace slam2d
