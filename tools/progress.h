// SPDX-License-Identifier: MIT
// Progress of long commands: a bar on a terminal, nothing until the summary otherwise.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace slam2d::tools {

/// Draws "[#####.....] done/total  rate/s  ETA  extra" on stderr at most 10 times a second
/// when stderr is a terminal; silent otherwise (the caller prints a summary line).
class ProgressBar {
 public:
  /// `enabled` false: silent even on a terminal (--quiet).
  ProgressBar(std::string label, bool enabled, std::size_t total)
      : label_(std::move(label)),
        total_(total),
        start_(Clock::now()),
        tty_(enabled && ::isatty(STDERR_FILENO) == 1) {}

  void Update(std::size_t done, const std::string& extra = "") {
    if (!tty_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100) && done < total_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double frac = total_ > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    const double eta = rate > 0 && total_ > done ? static_cast<double>(total_ - done) / rate : 0.0;
    std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.0f/s  ETA %.0fs  %s\033[K", label_.c_str(), bar.c_str(),
                 done, total_, rate, eta, extra.c_str());
    std::fflush(stderr);
  }

  void Finish() {
    if (tty_) std::fprintf(stderr, "\n");
  }

  bool tty() const { return tty_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::size_t total_;
  Clock::time_point start_;
  Clock::time_point last_{};
  bool tty_;
};

}  // namespace slam2d::tools
