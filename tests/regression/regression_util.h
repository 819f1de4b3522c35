// SPDX-License-Identifier: MIT
// Helpers of the regression tests: temporary inputs and "this read fails cleanly".
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "slam2d/core/error.h"

namespace slam2d::regression {

/// Writes `content` to a file named `name` in a per-process temporary directory.
inline std::string WriteTemp(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("slam2d_regression_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path;
}

/// Peak resident set size of this process so far, MiB.
inline double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

/// Expects `read()` to throw slam2d::ParseError whose message contains `needle` (any other
/// exception type, or none, fails); returns the error's line.
template <typename F>
std::size_t ExpectParseError(F&& read, const std::string& needle) {
  try {
    read();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(e.file() + ":", 0), 0u) << e.what();
    return e.line();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got " << typeid(e).name() << ": " << e.what();
    return 0;
  }
  ADD_FAILURE() << "no error (expected one containing '" << needle << "')";
  return 0;
}

}  // namespace slam2d::regression
