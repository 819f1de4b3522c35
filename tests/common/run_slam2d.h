// SPDX-License-Identifier: MIT
// Runs the slam2d command (SLAM2D_EXE, defined by the test target) and keeps what it printed.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace slam2d::testing {

struct RunResult {
  int code = 0;        ///< exit status (-1: did not exit normally)
  std::string output;  ///< stdout and stderr
};

inline RunResult RunSlam2d(const std::string& args) {
  const std::string cmd = std::string(SLAM2D_EXE) + " " + args + " 2>&1";
  RunResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) r.output += buf;
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace slam2d::testing
