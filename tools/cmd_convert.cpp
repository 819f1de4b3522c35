// SPDX-License-Identifier: MIT
// `slam2d convert IN OUT`: a laser log from any format slam2d reads to a ROS 1 bag, an MCAP
// file, a rosbag2 folder or a CARMEN log, by OUT's name (the writing lives in bag/).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "slam2d/bag/log_convert.h"

namespace slam2d::tools {
namespace {

struct ConvertArgs {
  std::string in, out;
  ConvertOptions convert;
  LogReadOptions read;
  double max_range = 0.0;
};

void Convert(const ConvertArgs& a) {
  LogReadOptions read = a.read;
  read.carmen.flaser_max_range = a.max_range;
  const auto t0 = std::chrono::steady_clock::now();
  const ConvertStats s = ConvertLog(a.in, read, a.out, a.convert);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu scans", s.output.c_str(), s.scans);
  if (s.odometry != 0) std::printf(", %zu ODOM", s.odometry);
  if (s.params != 0) std::printf(", %zu PARAM", s.params);
  std::printf(" (%s, %.2f s)\n", std::string(ToString(s.format)).c_str(), seconds);
  for (const std::string& n : s.notes) std::cerr << "slam2d convert: note: " << n << "\n";
}

}  // namespace

void RegisterConvertCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "convert", "Convert a laser log: CARMEN, ROS 1 bag, MCAP or rosbag2 folder, by OUT's name");
  auto a = std::make_shared<ConvertArgs>();
  cmd->add_option("IN", a->in, "Log to read: CARMEN log, ROS 1 bag, MCAP file or rosbag2 folder")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("OUT", a->out,
                  "Output: .bag (ROS 1), .mcap, a folder name ending in / (rosbag2), or .clf, "
                  ".log, .clf.gz, .log.gz (CARMEN)")
      ->required();
  cmd->add_option("--compression", a->convert.compression,
                  "Chunk compression: none, bz2 or lz4 (.bag); none, lz4 or zstd (MCAP)")
      ->check(CLI::IsMember({"none", "bz2", "lz4", "zstd"}));
  cmd->add_flag("--rosbag2", a->convert.rosbag2, "Write a rosbag2 folder (metadata.yaml + MCAP)");
  cmd->add_option("--max-range", a->max_range,
                  "The CARMEN log's 'no return' range, m (default: inferred)")
      ->check(CLI::NonNegativeNumber);
  AddBagOptions(*cmd, a->read.bag);
  cmd->callback([a] { Convert(*a); });
}

}  // namespace slam2d::tools
