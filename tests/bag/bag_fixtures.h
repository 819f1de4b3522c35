// SPDX-License-Identifier: MIT
// Test bags written at test time by independent implementations (python3-rosbag).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace slam2d::testing {

inline std::filesystem::path BagTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("slam2d_bag_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs a fixture script of tests/bag with Debian's python3; true on success.
inline bool RunFixture(const std::string& script_and_args) {
  const std::string cmd = std::string(SLAM2D_DEBIAN_PYTHON) + " " + SLAM2D_BAG_FIXTURES + "/" +
                          script_and_args + " > /dev/null";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace slam2d::testing

/// Writes a fixture bag or fails the test (python3-rosbag comes with tools/install-deps.sh).
#define SLAM2D_WRITE_FIXTURE(args)                                                          \
  ASSERT_TRUE(::slam2d::testing::RunFixture(args))                                          \
      << "fixture failed: " << (args) << " (needs Debian's python3-rosbag, python3-sensor-msgs," \
      << " python3-nav-msgs, python3-tf2-msgs: tools/install-deps.sh)"
