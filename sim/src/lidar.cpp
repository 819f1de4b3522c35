// SPDX-License-Identifier: MIT
#include "slam2d/sim/lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam2d/core/error.h"

namespace slam2d::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Distance along the sensor-frame bearing `a` to a disc centred at `c` (sensor frame), or inf.
double HitDisc(const Eigen::Vector2d& c, double radius, double a) {
  const Eigen::Vector2d d(std::cos(a), std::sin(a));
  const double b = c.dot(d);
  const double disc = b * b - (c.squaredNorm() - radius * radius);
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = b - std::sqrt(disc);
  return t > 0.0 ? t : std::numeric_limits<double>::infinity();
}

}  // namespace

LidarOptions FlaserLidar(std::size_t beams, double max_range) {
  if (beams < 2) throw Error("a scanner needs at least 2 beams");
  LidarOptions o;
  o.beams = beams;
  o.angle_min = -kPi / 2.0;
  o.angle_increment =
      beams % 2 == 1 ? kPi / static_cast<double>(beams - 1) : kPi / static_cast<double>(beams);
  o.max_range = max_range;
  return o;
}

std::vector<float> SimulateScan(const RayCaster& caster, const Pose2& T_world_sensor,
                                const LidarOptions& o, Rng& rng) {
  if (o.beams == 0 || !(o.max_range > o.min_range) || o.min_range < 0.0) {
    throw Error("lidar: need beams > 0 and 0 <= min_range < max_range");
  }
  // People: a Poisson-ish count (at most 3) of discs in the field of view, drawn per scan.
  std::vector<Eigen::Vector2d> people;
  double p_left = o.people_per_scan;
  for (int k = 0; k < 3 && p_left > 0.0; ++k, p_left -= 1.0) {
    if (!rng.Bernoulli(std::min(1.0, p_left))) break;
    const double fov = o.angle_increment * static_cast<double>(o.beams);
    const double a = o.angle_min + fov * rng.Uniform();
    const double r =
        rng.Uniform(0.5 + o.person_radius, std::max(0.5 + o.person_radius, o.person_max_distance));
    people.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  if (o.follower) {
    const double jx = rng.Normal(), jy = rng.Normal();
    people.push_back(o.follower_offset + o.follower_jitter * Eigen::Vector2d(jx, jy));
  }
  const Eigen::Vector2d origin = T_world_sensor.translation();
  const double no_return = o.max_range;
  const double max_valid = o.max_range - 0.02;
  std::vector<float> ranges(o.beams);
  for (std::size_t i = 0; i < o.beams; ++i) {
    const double bearing = o.angle_min + static_cast<double>(i) * o.angle_increment;
    double r = caster.Cast(origin, T_world_sensor.theta() + bearing, o.max_range);
    for (const Eigen::Vector2d& p : people) {
      // A person only occludes if it stands in front of the wall.
      r = std::min(r, HitDisc(p, o.person_radius, bearing));
    }
    // Always draw the same count per beam, so the random stream stays aligned between beams.
    const double u_drop = rng.Uniform();
    const double u_spur = rng.Uniform();
    const double u_spur_r = rng.Uniform();
    const double noise = rng.Normal();
    double reading;
    if (r >= o.max_range || r < o.min_range || u_drop < o.dropout_probability) {
      reading = no_return;
    } else if (u_spur < o.spurious_probability) {
      reading = o.min_range + (r - o.min_range) * u_spur_r;
    } else {
      reading = std::clamp(r + o.range_sigma * noise, o.min_range, max_valid);
    }
    if (reading != no_return && o.range_resolution > 0.0) {
      reading = std::round(reading / o.range_resolution) * o.range_resolution;
    }
    ranges[i] = static_cast<float>(reading);
  }
  return ranges;
}

}  // namespace slam2d::sim
