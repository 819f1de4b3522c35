// SPDX-License-Identifier: MIT
// Each subcommand of `slam2d` lives in cmd_<name>.cpp and registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

#include "slam2d/bag/bag_read_options.h"

namespace slam2d::tools {

void RegisterInfoCommand(CLI::App& app);
void RegisterOptimizeCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterEvalCommand(CLI::App& app);
void RegisterMapCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);
void RegisterConvertCommand(CLI::App& app);
void RegisterLocalizeCommand(CLI::App& app);
void RegisterMergeCommand(CLI::App& app);

/// The options that pick a ROS bag's topics and frames (each empty = the config's, else
/// automatic).
inline void AddBagOptions(CLI::App& cmd, BagReadOptions& o) {
  cmd.add_option("--scan-topic", o.scan_topic,
                 "Bag: sensor_msgs/LaserScan topic (default: the only one)");
  cmd.add_option("--odom-topic", o.odom_topic,
                 "Bag: nav_msgs/Odometry topic (default: the only one; none: odometry from tf)");
  cmd.add_option("--odom-frame", o.odom_frame,
                 "Bag: odometry frame (default: the odometry's frame_id)");
  cmd.add_option("--base-frame", o.base_frame,
                 "Bag: robot frame (default: the odometry's child_frame_id)");
}

/// The global -q/--quiet and -v/--verbose flags (main.cpp), set before a command runs.
/// Quiet: a command prints its result (scores, reports, JSON) and its warnings and errors, no
/// progress, notes or summaries. Verbose: more detail on stderr (run: each match and decision).
struct OutputLevel {
  bool quiet = false;
  bool verbose = false;
};
inline OutputLevel& Output() {
  static OutputLevel level;
  return level;
}

/// The options a config file gave (section input), each replaced by the command line's when
/// that one is given.
inline BagReadOptions OverriddenBy(BagReadOptions file, const BagReadOptions& cli) {
  for (auto member : {&BagReadOptions::scan_topic, &BagReadOptions::odom_topic,
                      &BagReadOptions::odom_frame, &BagReadOptions::base_frame}) {
    if (!(cli.*member).empty()) file.*member = cli.*member;
  }
  return file;
}

/// Exit code of a command that failed on bad input or a failed run.
inline constexpr int kExitFailure = 1;
/// Exit code for bad usage (CLI11's own errors).
inline constexpr int kExitUsage = 2;

}  // namespace slam2d::tools
