// SPDX-License-Identifier: MIT
#include "slam2d/sim/motion.h"

#include <algorithm>
#include <cmath>

#include "slam2d/core/error.h"

namespace slam2d::sim {

namespace {

double Approach(double current, double target, double max_delta) {
  return current + std::clamp(target - current, -max_delta, max_delta);
}

}  // namespace

Trajectory FollowWaypoints(const Pose2& start, const std::vector<Eigen::Vector2d>& waypoints,
                           const MotionOptions& o) {
  if (!(o.rate_hz > 0.0) || o.substeps < 1 || !(o.max_speed > 0.0) || !(o.max_turn_rate > 0.0) ||
      !(o.max_accel > 0.0) || !(o.max_turn_accel > 0.0)) {
    throw Error("motion: rate, substeps, speeds and accelerations must be positive");
  }
  const double period = 1.0 / o.rate_hz;
  const double dt = period / o.substeps;
  Trajectory out;
  Pose2 pose = start;
  double v = 0.0, w = 0.0;
  std::size_t target = 0;
  const auto max_steps = static_cast<std::size_t>(o.max_duration * o.rate_hz);
  const auto wait_steps = static_cast<std::size_t>(std::lround(o.initial_wait * o.rate_hz));
  for (std::size_t k = 0;; ++k) {
    out.push_back({static_cast<double>(k) * period, pose});
    const bool done = target >= waypoints.size();
    if (done && std::abs(v) < 1e-6 && std::abs(w) < 1e-6) break;
    if (k >= max_steps)
      throw Error("motion: the tour did not finish within max_duration (robot stuck?)");
    if (k < wait_steps) continue;
    for (int s = 0; s < o.substeps; ++s) {
      while (target < waypoints.size() &&
             (waypoints[target] - pose.translation()).norm() < o.waypoint_tolerance &&
             target + 1 < waypoints.size()) {
        ++target;
      }
      double v_cmd = 0.0, w_cmd = 0.0;
      if (target < waypoints.size()) {
        const Eigen::Vector2d to = waypoints[target] - pose.translation();
        const double dist = to.norm();
        const bool last = target + 1 == waypoints.size();
        if (last && dist < 0.05) {
          ++target;  // arrived: brake to a stop
        } else {
          const double err = NormalizeAngle(std::atan2(to.y(), to.x()) - pose.theta());
          w_cmd = std::clamp(o.heading_gain * err, -o.max_turn_rate, o.max_turn_rate);
          v_cmd = o.max_speed * std::max(0.0, 1.0 - std::abs(err) / o.turn_in_place_angle);
          if (last)
            v_cmd = std::min(v_cmd, std::sqrt(2.0 * o.max_accel * std::max(0.0, dist - 0.02)));
        }
      }
      v = Approach(v, v_cmd, o.max_accel * dt);
      w = Approach(w, w_cmd, o.max_turn_accel * dt);
      // Exact unicycle step for constant (v, w): the twist [v, 0, w] * dt.
      pose = pose * Pose2::Exp(Eigen::Vector3d(v * dt, 0.0, w * dt));
    }
  }
  return out;
}

}  // namespace slam2d::sim
