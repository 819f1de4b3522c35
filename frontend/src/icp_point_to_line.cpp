// SPDX-License-Identifier: MIT
// Point-to-line polish of an ICP pose (Censi 2008, "An ICP variant using a point-to-line
// metric"), by Gauss-Newton on the distances across the target's walls plus a lighter
// point-to-point term.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "slam2d/frontend/icp.h"

namespace slam2d {

Pose2 RefinePointToLine(const PointCloud2& source, const KdTree2& target, const Pose2& T_start,
                        double gate, int iterations, const IcpOptions& options,
                        TargetNormals* shared_normals, CorrespondenceSearch* shared_search) {
  // Target normals, fitted on first use (the pairs touch a fraction of the target).
  std::optional<TargetNormals> own_normals;
  TargetNormals& normals = TargetNormals::SharedOrOwn(shared_normals, own_normals, target, options);
  std::optional<CorrespondenceSearch> own_search;
  CorrespondenceSearch& search =
      CorrespondenceSearch::SharedOrOwn(shared_search, own_search, source, target);
  const std::size_t min_pairs = std::max<std::size_t>(options.min_correspondences, 3);
  Pose2 T = T_start;
  const double eps = options.point_to_point_weight;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    // Left perturbation T <- Exp(d) T, d = [dx, dy, dtheta] in the target frame:
    // q = T p moves by [dx, dy] + dtheta [-q_y, q_x].
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    // T * p with its sine and cosine taken once (Pose2's own formula: the same q).
    const double cos_t = std::cos(T.theta()), sin_t = std::sin(T.theta());
    for (const Correspondence& c : search.Find(T, gate)) {
      const Eigen::Vector2d& n = normals[c.target];
      if (n.isZero()) continue;
      const Eigen::Vector2d& p = source[c.source];
      const Eigen::Vector2d q(T.x() + cos_t * p.x() - sin_t * p.y(),
                              T.y() + sin_t * p.x() + cos_t * p.y());
      const Eigen::Vector2d e = q - target.points()[c.target];
      const double r = n.dot(e);
      const double w = KernelWeight(options.kernel, options.kernel_scale, std::abs(r));
      const Eigen::Vector3d J(n.x(), n.y(), n.y() * q.x() - n.x() * q.y());
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * r * J;
      if (eps > 0.0) {
        Eigen::Matrix<double, 2, 3> Jp;
        Jp << 1.0, 0.0, -q.y(), 0.0, 1.0, q.x();
        H.noalias() += eps * w * Jp.transpose() * Jp;
        g.noalias() += eps * w * Jp.transpose() * e;
      }
      ++used;
    }
    if (used < min_pairs) return T_start;
    // A corridor leaves H singular along its axis: the tiny damping keeps the step there 0.
    const Eigen::Vector3d d = -(H + 1e-9 * H.trace() * Eigen::Matrix3d::Identity()).ldlt().solve(g);
    if (!d.allFinite()) return T;
    T = Pose2(d.x(), d.y(), d.z()) * T;
    if (d.head<2>().norm() < options.translation_epsilon &&
        std::abs(d.z()) < options.rotation_epsilon) {
      break;
    }
  }
  return T;
}

}  // namespace slam2d
