// SPDX-License-Identifier: MIT
#include "slam2d/sim/simulator.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"

namespace slam2d::sim {

namespace {

enum Stream : std::uint64_t { kOdometryStream = 1, kLidarStream = 2, kRelationStream = 3 };

double RoundMicro(double t) { return std::round(t * 1e6) / 1e6; }

void CheckNoCollision(const World& world, const Trajectory& truth) {
  const std::vector<Segment> walls = world.Segments();
  for (const StampedPose& p : truth) {
    const Eigen::Vector2d x = p.pose.translation();
    for (const Segment& s : walls) {
      if (PointSegmentDistance(x, s.a, s.b) < 0.05) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "the robot hits a wall at (%.3f, %.3f), t = %.1f s: move the waypoints away",
                      x.x(), x.y(), p.timestamp);
        throw Error(buf);
      }
    }
    for (const Circle& c : world.pillars) {
      if ((x - c.center).norm() < c.radius + 0.05)
        throw Error("the robot hits a pillar: move the waypoints away");
    }
  }
}

}  // namespace

SimulationResult Simulate(const World& world, const SimulationOptions& options) {
  if (world.waypoints.empty())
    throw Error("world '" + world.name + "' has no waypoints: nothing to drive");
  SimulationResult result;
  Trajectory truth = FollowWaypoints(world.start, world.waypoints, options.motion);
  if (options.max_scans > 0 && truth.size() > options.max_scans) truth.resize(options.max_scans);
  CheckNoCollision(world, truth);
  for (StampedPose& p : truth) p.timestamp = RoundMicro(options.start_time + p.timestamp);

  Rng odom_rng(StreamSeed(options.seed, kOdometryStream));
  const std::vector<Pose2> odom = SimulateOdometry(truth, options.odometry, odom_rng);

  const RayCaster caster(world, options.grid_cell);
  Rng lidar_rng(StreamSeed(options.seed, kLidarStream));
  const double period = 1.0 / options.motion.rate_hz;
  result.scans.reserve(truth.size());
  result.odometry.reserve(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    LaserScan scan;
    scan.timestamp = truth[k].timestamp;
    scan.logger_timestamp = RoundMicro(truth[k].timestamp - options.start_time);
    scan.angle_min = options.lidar.angle_min;
    scan.angle_increment = options.lidar.angle_increment;
    scan.max_range = options.lidar.max_range;
    if (!options.lidar.follower ||
        truth[k].timestamp - truth[0].timestamp >= options.follower_after) {
      scan.ranges = SimulateScan(caster, truth[k].pose, options.lidar, lidar_rng);
    } else {
      LidarOptions alone = options.lidar;
      alone.follower = false;
      scan.ranges = SimulateScan(caster, truth[k].pose, alone, lidar_rng);
    }
    scan.pose = odom[k];
    scan.odometry = odom[k];
    scan.sensor = "FLASER";

    OdometryRecord rec;
    rec.timestamp = scan.timestamp;
    rec.logger_timestamp = scan.logger_timestamp;
    rec.pose = odom[k];
    if (k > 0) {
      const Pose2 d = odom[k - 1].between(odom[k]);
      rec.tv = d.translation().norm() / period;
      rec.rv = d.theta() / period;
    }
    result.odometry.push_back(rec);
    result.scans.push_back(std::move(scan));
  }
  Rng rel_rng(StreamSeed(options.seed, kRelationStream));
  result.relations = SampleRelations(truth, options.relations, rel_rng);
  result.ground_truth = std::move(truth);
  return result;
}

std::string FormatCarmenLog(const SimulationResult& result, const std::string& header_comment) {
  std::string out;
  out += "# CARMEN log simulated by slam2d simulate\n";
  if (!header_comment.empty()) out += "# " + header_comment + "\n";
  out += "# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp\n";
  out += "# message formats defined: ODOM FLASER\n";
  for (std::size_t k = 0; k < result.scans.size(); ++k) {
    if (k < result.odometry.size()) out += FormatOdom(result.odometry[k]) + "\n";
    out += FormatFlaser(result.scans[k]) + "\n";
  }
  return out;
}

void WriteSimulation(const std::string& dir, const World& world, const SimulationResult& result,
                     const SimulationOptions& options, const OutputOptions& output) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create output directory " + dir + ": " + ec.message());
  const std::filesystem::path d(dir);
  const std::string log = FormatCarmenLog(result, output.header_comment);
  if (output.gzip) {
    WriteBytesAtomically((d / "log.clf.gz").string(), GzipCompress(log));
  } else {
    WriteBytesAtomically((d / "log.clf").string(), log);
  }
  WriteTum((d / "groundtruth.tum").string(), result.ground_truth);
  WriteRelations((d / "relations").string(), result.relations);
  WriteMapPgmYaml((d / "groundtruth_map").string(), RasterizeWorld(world, options.raster));
  WriteWorld((d / "world.txt").string(), world);
}

}  // namespace slam2d::sim

namespace slam2d::sim {

std::string DescribeSimulation(const std::string& world_name, const SimulationOptions& o) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "world=%s seed=%llu rate=%g speed=%g turn_rate=%g beams=%zu angle_min=%.9g increment=%.9g "
      "max_range=%g range_sigma=%g dropout=%g spurious=%g people=%g alphas=%g,%g,%g,%g "
      "odom_scale=%g,%g max_scans=%zu",
      world_name.c_str(), static_cast<unsigned long long>(o.seed), o.motion.rate_hz,
      o.motion.max_speed, o.motion.max_turn_rate, o.lidar.beams, o.lidar.angle_min,
      o.lidar.angle_increment, o.lidar.max_range, o.lidar.range_sigma, o.lidar.dropout_probability,
      o.lidar.spurious_probability, o.lidar.people_per_scan, o.odometry.alpha1, o.odometry.alpha2,
      o.odometry.alpha3, o.odometry.alpha4, o.odometry.translation_scale, o.odometry.rotation_scale,
      o.max_scans);
  std::string d = buf;
  if (o.lidar.follower) {
    std::snprintf(buf, sizeof buf, " follower=%g,%g follower_after=%g", o.lidar.follower_offset.x(),
                  o.lidar.follower_offset.y(), o.follower_after);
    d += buf;
  }
  return d;
}

SimulationStats ComputeStats(const SimulationResult& r, double max_range) {
  SimulationStats s;
  s.scans = r.scans.size();
  const Trajectory& gt = r.ground_truth;
  if (gt.empty()) return s;
  s.duration = gt.back().timestamp - gt.front().timestamp;
  for (std::size_t k = 1; k < gt.size(); ++k) {
    s.path_length += (gt[k].pose.translation() - gt[k - 1].pose.translation()).norm();
    s.total_rotation += std::abs(NormalizeAngle(gt[k].pose.theta() - gt[k - 1].pose.theta()));
  }
  // Odometry expressed in the world frame by aligning its first pose with the truth's.
  const Pose2 T_world_odom = gt.front().pose * r.scans.front().odometry.inverse();
  const Pose2 end = T_world_odom * r.scans.back().odometry;
  s.final_drift = (end.translation() - gt.back().pose.translation()).norm();
  s.final_heading_drift = std::abs(NormalizeAngle(end.theta() - gt.back().pose.theta()));
  std::size_t readings = 0, no_return = 0;
  for (const LaserScan& scan : r.scans) {
    for (float v : scan.ranges) {
      ++readings;
      if (v >= max_range) ++no_return;
    }
  }
  s.no_return_fraction =
      readings ? static_cast<double>(no_return) / static_cast<double>(readings) : 0.0;
  return s;
}

}  // namespace slam2d::sim
