// SPDX-License-Identifier: MIT
#include "slam2d/eval/alignment.h"

#include <cmath>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {

Pose2 AlignRigid2D(const std::vector<Eigen::Vector2d>& src,
                   const std::vector<Eigen::Vector2d>& ref) {
  if (src.size() != ref.size()) {
    throw Error("alignment: " + std::to_string(src.size()) + " source points but " +
                std::to_string(ref.size()) + " reference points");
  }
  if (src.size() < 2) {
    throw Error("alignment needs at least 2 associated poses, got " + std::to_string(src.size()));
  }
  const double n = static_cast<double>(src.size());
  Eigen::Vector2d mu_src = Eigen::Vector2d::Zero(), mu_ref = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    mu_src += src[i];
    mu_ref += ref[i];
  }
  mu_src /= n;
  mu_ref /= n;
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i)
    S += (ref[i] - mu_ref) * (src[i] - mu_src).transpose();
  // In 2-D the optimal angle is atan2 of the antisymmetric over the symmetric part of S
  // (Horn's closed form); it equals Umeyama's SVD solution and has no reflection case.
  const double sin_part = S(1, 0) - S(0, 1);
  const double cos_part = S(0, 0) + S(1, 1);
  const double theta =
      (std::abs(sin_part) + std::abs(cos_part) > 0.0) ? std::atan2(sin_part, cos_part) : 0.0;
  const Pose2 R(0.0, 0.0, theta);
  const Eigen::Vector2d t = mu_ref - R.rotation() * mu_src;
  return {t, theta};
}

Trajectory TransformTrajectory(const Pose2& T, const Trajectory& trajectory) {
  Trajectory out;
  out.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) out.push_back({p.timestamp, T * p.pose});
  return out;
}

}  // namespace slam2d
