// SPDX-License-Identifier: MIT
// Test bags written at test time by independent implementations (python3-rosbag).
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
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

/// True where a missing tool must fail a test instead of skipping it (CI, or
/// SLAM2D_REQUIRE_SHARED_DATA=1 as CI sets it).
inline bool FixturesRequired() {
  const char* ci = std::getenv("CI");
  const char* req = std::getenv("SLAM2D_REQUIRE_SHARED_DATA");
  return (ci != nullptr && std::string(ci) == "true") ||
         (req != nullptr && std::string(req) == "1");
}

/// Installs the MCAP fixture's npm packages (tests/bag/mcap_fixture/package.json) into the build
/// tree once, under a lock (ctest runs tests in parallel); empty on success, else why not.
inline std::string PrepareMcapFixture() {
  const std::string dir = SLAM2D_MCAP_FIXTURE_DIR;
  if (std::filesystem::exists(dir + "/node_modules/@mcap/core/package.json") &&
      std::filesystem::exists(dir + "/node_modules/.slam2d-installed")) {
    return "";
  }
  if (std::system("command -v node > /dev/null && command -v npm > /dev/null") != 0)
    return "node and npm not found";
  const std::string cmd =
      "cd " + dir + " && flock .lock sh -c 'test -e node_modules/.slam2d-installed || " +
      "(npm install --no-audit --no-fund --loglevel=error > npm-install.log 2>&1 && " +
      "touch node_modules/.slam2d-installed)'";
  if (std::system(cmd.c_str()) != 0) return "npm install failed (see " + dir + "/npm-install.log)";
  return "";
}

/// Runs tests/bag/mcap_fixture/carmen_to_mcap.js with node; true on success.
inline bool RunMcapFixture(const std::string& args) {
  const std::string cmd = "NODE_PATH=" + std::string(SLAM2D_MCAP_FIXTURE_DIR) +
                          "/node_modules node " + SLAM2D_BAG_FIXTURES +
                          "/mcap_fixture/carmen_to_mcap.js " + args + " > /dev/null";
  return std::system(cmd.c_str()) == 0;
}

/// What a checker script printed (stdout and stderr) and its exit status.
struct CheckerResult {
  int code = -1;
  std::string output;
};

inline CheckerResult RunCommand(const std::string& cmd) {
  CheckerResult r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) r.output += buf;
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs a checker of tests/bag with Debian's python3 (where python3-rosbag lives).
inline CheckerResult RunPythonChecker(const std::string& script_and_args) {
  return RunCommand(std::string(SLAM2D_DEBIAN_PYTHON) + " " + SLAM2D_BAG_FIXTURES + "/" +
                    script_and_args);
}

/// Runs tests/bag/mcap_fixture/check_mcap.js with node and the fixture's npm packages.
inline CheckerResult RunMcapChecker(const std::string& args) {
  return RunCommand("NODE_PATH=" + std::string(SLAM2D_MCAP_FIXTURE_DIR) + "/node_modules node " +
                    SLAM2D_BAG_FIXTURES + "/mcap_fixture/check_mcap.js " + args);
}

}  // namespace slam2d::testing

/// Makes the npm packages of the MCAP fixture ready, or skips the test (fails it in CI).
#define SLAM2D_REQUIRE_MCAP_FIXTURE()                                                           \
  do {                                                                                          \
    const std::string why = ::slam2d::testing::PrepareMcapFixture();                            \
    if (!why.empty()) {                                                                         \
      if (::slam2d::testing::FixturesRequired()) FAIL() << "MCAP fixture unavailable: " << why; \
      GTEST_SKIP() << "MCAP fixture unavailable (" << why                                       \
                   << "): needs node, npm and the npm registry";                                \
    }                                                                                           \
  } while (0)

#define SLAM2D_WRITE_MCAP(args) \
  ASSERT_TRUE(::slam2d::testing::RunMcapFixture(args)) << "MCAP fixture failed: " << (args)

/// Writes a fixture bag or fails the test (python3-rosbag comes with tools/install-deps.sh).
#define SLAM2D_WRITE_FIXTURE(args)                                                               \
  ASSERT_TRUE(::slam2d::testing::RunFixture(args))                                               \
      << "fixture failed: " << (args) << " (needs Debian's python3-rosbag, python3-sensor-msgs," \
      << " python3-nav-msgs, python3-tf2-msgs: tools/install-deps.sh)"
