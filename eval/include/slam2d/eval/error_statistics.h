// SPDX-License-Identifier: MIT
// Summary statistics of per-pose / per-relation errors, in the definitions of the tools users
// compare against (Cartographer's compute_relations_metrics, evo_ape / evo_rpe).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <vector>

namespace slam2d {

/// Mean and *sample* standard deviation sqrt(sum (v - mean)^2 / (n - 1)), as printed by
/// Cartographer's compute_relations_metrics ("mean +/- std"). std is 0 when n < 2; both are 0
/// for an empty input.
struct MeanStd {
  double mean = 0.0;
  double std = 0.0;
};
MeanStd MeanAndSampleStd(const std::vector<double>& values);

/// evo's statistics of an error vector (evo.core.metrics, `get_all_statistics`):
/// rmse = sqrt(sum e^2 / n), mean, median (mean of the two middle values for even n),
/// std = *population* standard deviation sqrt(sum (e - mean)^2 / n) (numpy's default),
/// min, max, sse = sum e^2. All 0 for an empty input.
struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;
};
ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors);

std::ostream& operator<<(std::ostream& os, const MeanStd& s);
std::ostream& operator<<(std::ostream& os, const ErrorStatistics& s);

}  // namespace slam2d
