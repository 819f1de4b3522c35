// SPDX-License-Identifier: MIT
// Locating ../shared/data from tests: skip with a message where it is absent, fail in CI.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace slam2d::testing {

/// Root of the shared datasets: $SLAM2D_SHARED_DATA, else the compiled-in default.
inline std::filesystem::path SharedDataRoot() {
  if (const char* env = std::getenv("SLAM2D_SHARED_DATA"); env != nullptr && *env != '\0') {
    return env;
  }
  return SLAM2D_DEFAULT_SHARED_DATA;
}

inline bool SharedDataRequired() {
  const char* env = std::getenv("SLAM2D_REQUIRE_SHARED_DATA");
  return env != nullptr && std::string(env) == "1";
}

/// Path of a shared data file.
inline std::filesystem::path SharedData(const std::string& relative) {
  return SharedDataRoot() / relative;
}

/// Source tree path (for shipped data/).
inline std::filesystem::path SourcePath(const std::string& relative) {
  return std::filesystem::path(SLAM2D_SOURCE_DIR) / relative;
}

}  // namespace slam2d::testing

/// Skips the test (or fails it when SLAM2D_REQUIRE_SHARED_DATA=1) if the file is missing.
#define SLAM2D_REQUIRE_SHARED_FILE(path)                                                 \
  do {                                                                                   \
    if (!std::filesystem::exists(path)) {                                                \
      if (::slam2d::testing::SharedDataRequired()) {                                     \
        FAIL() << "shared data file missing (SLAM2D_REQUIRE_SHARED_DATA=1): " << (path); \
      }                                                                                  \
      GTEST_SKIP() << "shared data not found: " << (path)                                \
                   << " (set SLAM2D_SHARED_DATA to ../shared/data)";                     \
    }                                                                                    \
  } while (0)
