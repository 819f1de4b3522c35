// SPDX-License-Identifier: MIT
// The SE(2) edge error of graph-based SLAM and its analytic Jacobians.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "slam2d/core/pose2.h"

namespace slam2d {

/// Error of an edge, Grisetti et al. 2010 ("A Tutorial on Graph-Based SLAM"), eq. 30:
/// e_ij = t2v(Z_ij^-1 (X_i^-1 X_j)) in [x, y, theta] (m, m, rad; angle wrapped to (-pi, pi]).
/// This is also g2o's EDGE_SE2 error, so sum e^T Omega e is g2o's chi2.
inline Eigen::Vector3d EdgeError(const Pose2& xi, const Pose2& xj, const Pose2& zij) {
  return zij.between(xi.between(xj)).vector();
}

/// Error and Jacobians of an edge with respect to additive increments of the state vectors
/// [x, y, theta] of X_i and X_j (Grisetti et al. 2010, eqs. 32-33):
///   A_ij = [[-Rz^T Ri^T, Rz^T dRi^T/dtheta_i (tj - ti)], [0 0 -1]],
///   B_ij = [[ Rz^T Ri^T, 0], [0 0 1]].
struct EdgeLinearization {
  Eigen::Vector3d error;
  Eigen::Matrix3d A;  ///< d e / d x_i
  Eigen::Matrix3d B;  ///< d e / d x_j
};

inline EdgeLinearization LinearizeEdge(const Pose2& xi, const Pose2& xj, const Pose2& zij) {
  const double ci = std::cos(xi.theta()), si = std::sin(xi.theta());
  const double cz = std::cos(zij.theta()), sz = std::sin(zij.theta());
  const double dx = xj.x() - xi.x(), dy = xj.y() - xi.y();
  // Ri^T (tj - ti) and its derivative with respect to theta_i.
  const double lx = ci * dx + si * dy, ly = -si * dx + ci * dy;
  const double dlx = -si * dx + ci * dy, dly = -ci * dx - si * dy;
  // M = Rz^T Ri^T = R(theta_i + theta_z)^T.
  const double cm = cz * ci - sz * si, sm = sz * ci + cz * si;
  EdgeLinearization out;
  const double ex = lx - zij.x(), ey = ly - zij.y();
  out.error << cz * ex + sz * ey, -sz * ex + cz * ey,
      NormalizeAngle(xj.theta() - xi.theta() - zij.theta());
  out.B << cm, sm, 0.0, -sm, cm, 0.0, 0.0, 0.0, 1.0;
  out.A << -cm, -sm, cz * dlx + sz * dly, sm, -cm, -sz * dlx + cz * dly, 0.0, 0.0, -1.0;
  return out;
}

}  // namespace slam2d
