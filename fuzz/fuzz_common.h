// SPDX-License-Identifier: MIT
// Shared scaffolding of the libFuzzer harnesses: the input goes to a per-process temporary
// file (the readers take paths), and only slam2d::Error may escape a reader.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "slam2d/core/error.h"

namespace slam2d::fuzz {

/// Directory for the per-run input file: /dev/shm when present (no disk I/O), else the
/// system temporary directory.
inline std::filesystem::path ScratchDir() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

/// Writes the fuzz input to "<scratch>/slam2d-fuzz-<pid><suffix>" (overwritten on every run,
/// removed at exit) and returns its path. The suffix matters to readers that pick a format or
/// decompression from the extension.
inline std::string WriteInput(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  static const std::string path =
      (ScratchDir() / ("slam2d-fuzz-" + std::to_string(::getpid()) + suffix)).string();
  static const bool registered = [] {
    std::atexit([] { std::remove(path.c_str()); });
    return true;
  }();
  (void)registered;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Runs `body`; slam2d::Error (ParseError included) is the expected way to reject input, any
/// other exception is a bug and aborts so that libFuzzer records the input as a crash.
template <typename Body>
void ExpectOnlySlam2dErrors(Body&& body) {
  try {
    body();
  } catch (const slam2d::Error&) {
    // A clean rejection.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: unexpected non-std exception\n");
    std::abort();
  }
}

}  // namespace slam2d::fuzz
