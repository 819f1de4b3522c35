// SPDX-License-Identifier: MIT
// A portable, seeded random source: the same seed gives the same numbers on every platform.
#pragma once

#include <cstdint>
#include <random>

namespace slam2d::sim {

/// std::mt19937_64 (its output sequence is fixed by the C++ standard) with our own uniform and
/// normal transforms, since std::uniform_real_distribution / std::normal_distribution differ
/// between standard libraries.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal N(0, 1) by the Box-Muller transform (no cached second value, so the
  /// stream position depends only on the number of calls).
  double Normal();
  /// N(mean, sigma^2); sigma <= 0 returns `mean` without drawing.
  double Normal(double mean, double sigma) { return sigma > 0.0 ? mean + sigma * Normal() : mean; }
  /// True with probability p (always draws one number).
  bool Bernoulli(double p) { return Uniform() < p; }
  /// Uniform integer in [0, n) (n > 0), by rejection, portable.
  std::uint64_t Index(std::uint64_t n);

 private:
  std::mt19937_64 engine_;
};

/// Derives independent stream seeds from one user seed (SplitMix64 of seed + stream).
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace slam2d::sim
