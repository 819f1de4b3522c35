// SPDX-License-Identifier: MIT
#include "slam2d/eval/error_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <ostream>

namespace slam2d {

MeanStd MeanAndSampleStd(const std::vector<double>& values) {
  MeanStd s;
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) return s;
  double sum_sq = 0.0;
  for (const double v : values) sum_sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(sum_sq / (n - 1.0));
  return s;
}

ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  s.mean = std::accumulate(errors.begin(), errors.end(), 0.0) / n;
  double sum_dev = 0.0;
  for (const double e : errors) {
    s.sse += e * e;
    sum_dev += (e - s.mean) * (e - s.mean);
  }
  s.rmse = std::sqrt(s.sse / n);
  s.std = std::sqrt(sum_dev / n);
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  const std::size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  return s;
}

std::ostream& operator<<(std::ostream& os, const MeanStd& s) {
  return os << s.mean << " +/- " << s.std;
}

std::ostream& operator<<(std::ostream& os, const ErrorStatistics& s) {
  return os << "ErrorStatistics(n=" << s.count << ", rmse=" << s.rmse << ", mean=" << s.mean
            << ", median=" << s.median << ", std=" << s.std << ", min=" << s.min
            << ", max=" << s.max << ")";
}

}  // namespace slam2d
