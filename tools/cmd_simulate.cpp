// SPDX-License-Identifier: MIT
// `slam2d simulate`: a robot with a lidar and noisy odometry in a 2-D world -> a dataset.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "slam2d/core/error.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d::tools {

namespace {

struct SimulateArgs {
  std::string world;
  std::string out;
  bool no_gzip = false;
  bool list = false;
  double fov_deg = 180.0;
  std::vector<double> follower;  ///< x, y of a person walking with the robot (sensor frame)
  std::size_t start_index = 0;   ///< the tour starts at this waypoint (0 = the world's start)
  sim::SimulationOptions options;
};

void RunSimulate(const SimulateArgs& a) {
  using namespace slam2d::sim;
  if (a.list) {
    for (const std::string& n : BuiltinWorldNames()) std::cout << n << "\n";
    return;
  }
  if (a.world.empty() || a.out.empty())
    throw Error("simulate: --world and -o/--output are required");
  if (std::abs(a.fov_deg - 180.0) > 1e-9) {
    throw Error(
        "simulate: CARMEN FLASER logs hold 180-degree front scans (CarmenReader assumes beam i at "
        "-90 deg + i * 180/(n-1 or n)); --fov-deg must be 180");
  }
  SimulationOptions o = a.options;
  if (!a.follower.empty()) {
    const Eigen::Vector2d at(a.follower[0], a.follower[1]);
    if (!at.allFinite() || at.norm() <= o.lidar.person_radius) {
      throw Error("simulate: --follower X,Y must be finite and farther than a person's radius (" +
                  std::to_string(o.lidar.person_radius) + " m) from the sensor");
    }
    o.lidar.follower = true;
    o.lidar.follower_offset = at;
  }
  const LidarOptions flaser = FlaserLidar(o.lidar.beams, o.lidar.max_range);
  o.lidar.angle_min = flaser.angle_min;
  o.lidar.angle_increment = flaser.angle_increment;

  World world;
  bool builtin = false;
  for (const std::string& n : BuiltinWorldNames()) builtin = builtin || n == a.world;
  if (builtin) {
    world = BuiltinWorld(a.world);
  } else if (std::filesystem::exists(a.world)) {
    world = ReadWorld(a.world);
  } else {
    throw Error("simulate: '" + a.world +
                "' is neither a built-in world (see --list-worlds) nor a file");
  }
  const std::string name =
      world.name.empty() ? std::filesystem::path(a.world).stem().string() : world.name;
  world = TourFrom(world, a.start_index);

  const auto t0 = std::chrono::steady_clock::now();
  const SimulationResult result = Simulate(world, o);
  const auto t1 = std::chrono::steady_clock::now();
  OutputOptions out;
  out.gzip = !a.no_gzip;
  out.header_comment = DescribeSimulation(name, o);
  if (a.start_index != 0) out.header_comment += " start_index=" + std::to_string(a.start_index);
  if (o.start_time != SimulationOptions{}.start_time) {
    char t[64];
    std::snprintf(t, sizeof t, " start_time=%.6f", o.start_time);
    out.header_comment += t;
  }
  WriteSimulation(a.out, world, result, o, out);
  const auto t2 = std::chrono::steady_clock::now();
  if (Output().quiet) return;

  const SimulationStats s = ComputeStats(result, o.lidar.max_range);
  const double sim_s = std::chrono::duration<double>(t1 - t0).count();
  const double write_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf(
      "world %s: %zu scans x %zu beams, %.1f s of robot time, %.1f m driven, %.0f deg turned\n",
      name.c_str(), s.scans, o.lidar.beams, s.duration, s.path_length,
      s.total_rotation * 57.29577951308232);
  std::printf("odometry drift at the end: %.2f m (%.2f %% of the path), %.1f deg\n", s.final_drift,
              s.path_length > 0 ? 100.0 * s.final_drift / s.path_length : 0.0,
              s.final_heading_drift * 57.29577951308232);
  std::printf("relations: %zu; no-return readings: %.1f %%\n", result.relations.size(),
              100.0 * s.no_return_fraction);
  std::printf("simulated in %.3f s, written in %.3f s to %s\n", sim_s, write_s, a.out.c_str());
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  sim::SimulationOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a robot with a 2-D lidar and wheel odometry in a polygonal world; writes "
      "OUT/log.clf.gz "
      "(FLASER + ODOM), groundtruth.tum, relations, groundtruth_map.pgm/.yaml and world.txt");
  cmd->add_option("--world", args->world,
                  "built-in world (office, corridor, hall, building) or a world file");
  cmd->add_option("-o,--output", args->out, "output directory");
  // The old spelling, hidden from --help.
  auto* out =
      cmd->add_option("--out", args->out, "output directory (deprecated: -o/--output)")->group("");
  cmd->add_flag("--list-worlds", args->list, "print the built-in worlds and exit");
  cmd->add_option("--seed", o.seed, "random seed (the same seed gives byte-identical output)")
      ->capture_default_str();
  cmd->add_option("--max-scans", o.max_scans, "stop after this many scans (0 = whole tour)")
      ->capture_default_str();
  cmd->add_flag("--no-gzip", args->no_gzip, "write log.clf instead of log.clf.gz");
  cmd->add_option("--start-index", args->start_index,
                  "start the tour at this waypoint, facing the next (0 = the world's start)")
      ->capture_default_str();
  cmd->add_option("--start-time", o.start_time, "ipc timestamp of the first scan, s")
      ->capture_default_str();
  // Robot.
  cmd->add_option("--rate", o.motion.rate_hz, "lidar and odometry rate, Hz")->capture_default_str();
  cmd->add_option("--speed", o.motion.max_speed, "maximum speed, m/s")->capture_default_str();
  cmd->add_option("--accel", o.motion.max_accel, "maximum acceleration, m/s^2")
      ->capture_default_str();
  cmd->add_option("--turn-rate", o.motion.max_turn_rate, "maximum turn rate, rad/s")
      ->capture_default_str();
  // Lidar.
  cmd->add_option("--beams", o.lidar.beams, "beams per scan (181: 1 deg, 360: 0.5 deg)")
      ->capture_default_str();
  cmd->add_option("--fov-deg", args->fov_deg, "field of view, deg (FLASER: 180)")
      ->capture_default_str();
  cmd->add_option("--max-range", o.lidar.max_range, "m; no returns are stored at this value")
      ->capture_default_str();
  cmd->add_option("--range-sigma", o.lidar.range_sigma, "range noise, m (1 sigma)")
      ->capture_default_str();
  cmd->add_option("--dropout", o.lidar.dropout_probability, "per-beam probability of no return")
      ->capture_default_str();
  cmd->add_option("--spurious", o.lidar.spurious_probability,
                  "per-beam probability of a random short return")
      ->capture_default_str();
  cmd->add_option("--people", o.lidar.people_per_scan, "expected people in view per scan")
      ->capture_default_str();
  cmd->add_option("--follower", args->follower,
                  "X,Y: a person walking with the robot at this offset (m, sensor frame: x ahead, "
                  "y left) on every scan (default: none)")
      ->expected(2)
      ->delimiter(',')
      ->default_str("");
  cmd->add_option("--follower-after", o.follower_after,
                  "s after the first scan: the follower joins then")
      ->capture_default_str();
  // Odometry (Thrun et al., Probabilistic Robotics, Table 5.6).
  cmd->add_option("--alpha1", o.odometry.alpha1, "rotation noise from rotation, rad^2/rad^2")
      ->capture_default_str();
  cmd->add_option("--alpha2", o.odometry.alpha2, "rotation noise from translation, rad^2/m^2")
      ->capture_default_str();
  cmd->add_option("--alpha3", o.odometry.alpha3, "translation noise from translation, m^2/m^2")
      ->capture_default_str();
  cmd->add_option("--alpha4", o.odometry.alpha4, "translation noise from rotation, m^2/rad^2")
      ->capture_default_str();
  cmd->add_option("--odom-trans-scale", o.odometry.translation_scale,
                  "systematic odometry distance scale")
      ->capture_default_str();
  cmd->add_option("--odom-rot-scale", o.odometry.rotation_scale,
                  "systematic odometry rotation scale")
      ->capture_default_str();
  cmd->callback([args, out] {
    if (out->count() > 0) {
      std::cerr << "slam2d simulate: warning: --out is deprecated; use -o/--output\n";
    }
    RunSimulate(*args);
  });
}

}  // namespace slam2d::tools
