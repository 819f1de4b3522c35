// SPDX-License-Identifier: MIT
// The relations metric of the raw odometry of intel.clf and aces.clf against a second,
// straightforward implementation in this file: its own reader of the logs' FLASER lines and of
// the relations files, its own SE(2) algebra (3 x 3 homogeneous matrices) and its own
// statistics. slam2d's readers and ComputeRelationsMetric must agree with it relation by
// relation, so neither the metric nor the readers feeding it can drift unnoticed.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/relations.h"
#include "slam2d/eval/metrics.h"

namespace slam2d {
namespace {

// ---- The oracle ----

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 Homogeneous(double x, double y, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {{{c, -s, x}, {s, c, y}, {0.0, 0.0, 1.0}}};
}

Mat3 Multiply(const Mat3& a, const Mat3& b) {
  Mat3 m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) m[i][j] += a[i][k] * b[k][j];
    }
  }
  return m;
}

/// Inverse of a rigid motion [R t; 0 1]: [R^T -R^T t; 0 1].
Mat3 InverseRigid(const Mat3& a) {
  Mat3 m{};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) m[i][j] = a[j][i];
    m[i][2] = -(a[0][i] * a[0][2] + a[1][i] * a[1][2]);
  }
  m[2][2] = 1.0;
  return m;
}

/// Every line of a gzip file, read with zlib directly.
std::vector<std::string> GzipLines(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr) << path;
  std::vector<std::string> lines;
  if (f == nullptr) return lines;
  std::string line;
  char buf[4096];
  while (gzgets(f, buf, sizeof buf) != nullptr) {
    line += buf;
    if (line.back() != '\n') continue;  // a longer line: read on
    line.pop_back();
    lines.push_back(line);
    line.clear();
  }
  if (!line.empty()) lines.push_back(line);
  gzclose(f);
  return lines;
}

/// FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp:
/// the odometry by ipc stamp in microseconds, the first line winning when a stamp repeats.
std::map<long long, Mat3> OdometryByStamp(const std::string& log, std::size_t& scans) {
  std::map<long long, Mat3> odometry;
  scans = 0;
  for (const std::string& line : GzipLines(log)) {
    std::istringstream in(line);
    std::string tag;
    int n = 0;
    if (!(in >> tag) || tag != "FLASER" || !(in >> n)) continue;
    std::vector<double> v(static_cast<std::size_t>(n) + 7);
    for (double& x : v) in >> x;
    EXPECT_TRUE(in) << line.substr(0, 80);
    const double* odom = &v[static_cast<std::size_t>(n) + 3];
    odometry.emplace(std::llround(odom[3] * 1e6), Homogeneous(odom[0], odom[1], odom[2]));
    ++scans;
  }
  return odometry;
}

struct OracleResult {
  std::size_t scans = 0, relations = 0;
  std::vector<double> translation_m, rotation_deg;  ///< per relation, in file order
};

/// t1 t2 x y z roll pitch yaw per line; E = (P1^-1 P2) Z^-1, |t(E)| and |angle(E)|.
OracleResult Oracle(const std::string& log, const std::string& relations_path) {
  OracleResult r;
  const std::map<long long, Mat3> odometry = OdometryByStamp(log, r.scans);
  std::ifstream in(relations_path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    double t1, t2, x, y, z, roll, pitch, yaw;
    if (!(fields >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw)) continue;
    ++r.relations;
    const auto p1 = odometry.find(std::llround(t1 * 1e6));
    const auto p2 = odometry.find(std::llround(t2 * 1e6));
    if (p1 == odometry.end() || p2 == odometry.end()) {
      ADD_FAILURE() << "relation stamp without a scan: " << line;
      continue;
    }
    const Mat3 e = Multiply(Multiply(InverseRigid(p1->second), p2->second),
                            InverseRigid(Homogeneous(x, y, yaw)));
    r.translation_m.push_back(std::hypot(e[0][2], e[1][2]));
    r.rotation_deg.push_back(std::abs(std::atan2(e[1][0], e[0][0])) * 180.0 / std::numbers::pi);
  }
  return r;
}

/// Mean and sample standard deviation of f(v) over the values.
template <typename F>
std::pair<double, double> MeanSampleStd(const std::vector<double>& values, F f) {
  double sum = 0.0;
  for (const double v : values) sum += f(v);
  const double mean = sum / static_cast<double>(values.size());
  double dev = 0.0;
  for (const double v : values) dev += (f(v) - mean) * (f(v) - mean);
  return {mean, std::sqrt(dev / static_cast<double>(values.size() - 1))};
}

// ---- The test ----

/// One pose per FLASER record, at its ipc timestamp, in file order (intel's stamps step back
/// 631 times; they must not be sorted away). In these raw logs the scan pose is the odometry.
Trajectory RawOdometry(const std::string& log) {
  CarmenReader reader(log);
  Trajectory t;
  while (auto record = reader.Next()) {
    if (const auto* scan = std::get_if<LaserScan>(&*record);
        scan != nullptr && scan->sensor == "FLASER") {
      t.push_back({scan->timestamp, scan->odometry});
    }
  }
  return t;
}

struct Dataset {
  const char* log;
  const char* relations;
  std::size_t scans;            ///< zcat LOG | grep -c ^FLASER
  std::size_t relations_count;  ///< wc -l RELATIONS
};

// Keeps gtest from dumping the struct's bytes into the test names.
void PrintTo(const Dataset& d, std::ostream* os) { *os << d.log; }

class RawOdometryRelations : public ::testing::TestWithParam<Dataset> {};

void ExpectRelative(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-9 * std::max(1.0, std::abs(expected))) << what;
}

TEST_P(RawOdometryRelations, AgreesWithTheStraightforwardImplementation) {
  const Dataset& d = GetParam();
  const auto log = testing::SharedData(d.log);
  const auto rel_path = testing::SharedData(d.relations);
  SLAM2D_REQUIRE_SHARED_FILE(log);
  SLAM2D_REQUIRE_SHARED_FILE(rel_path);
  const OracleResult oracle = Oracle(log.string(), rel_path.string());
  ASSERT_EQ(oracle.scans, d.scans);
  ASSERT_EQ(oracle.relations, d.relations_count);
  ASSERT_EQ(oracle.translation_m.size(), d.relations_count);

  const Trajectory odom = RawOdometry(log.string());
  ASSERT_EQ(odom.size(), d.scans);
  const RelationsMetric m = ComputeRelationsMetric(odom, ReadRelations(rel_path.string()));
  EXPECT_EQ(m.count, d.relations_count);
  ASSERT_EQ(m.scored, d.relations_count);
  EXPECT_EQ(m.outside, 0u);
  EXPECT_EQ(m.interpolated, 0u);  // every relation stamp is a FLASER stamp
  for (std::size_t i = 0; i < m.errors.size(); ++i) {
    ASSERT_NEAR(m.errors[i].translation_m, oracle.translation_m[i], 1e-9) << "relation " << i;
    ASSERT_NEAR(m.errors[i].rotation_rad * 180.0 / std::numbers::pi, oracle.rotation_deg[i], 1e-9)
        << "relation " << i;
  }
  const auto id = [](double v) { return v; };
  const auto sq = [](double v) { return v * v; };
  const auto [t_abs, t_abs_std] = MeanSampleStd(oracle.translation_m, id);
  const auto [t_sq, t_sq_std] = MeanSampleStd(oracle.translation_m, sq);
  const auto [r_abs, r_abs_std] = MeanSampleStd(oracle.rotation_deg, id);
  const auto [r_sq, r_sq_std] = MeanSampleStd(oracle.rotation_deg, sq);
  ExpectRelative(m.translation_abs_m.mean, t_abs, "abs translation mean");
  ExpectRelative(m.translation_abs_m.std, t_abs_std, "abs translation std");
  ExpectRelative(m.translation_sq_m2.mean, t_sq, "squared translation mean");
  ExpectRelative(m.translation_sq_m2.std, t_sq_std, "squared translation std");
  ExpectRelative(m.rotation_abs_deg.mean, r_abs, "abs rotation mean");
  ExpectRelative(m.rotation_abs_deg.std, r_abs_std, "abs rotation std");
  ExpectRelative(m.rotation_sq_deg2.mean, r_sq, "squared rotation mean");
  ExpectRelative(m.rotation_sq_deg2.std, r_sq_std, "squared rotation std");
  // Raw odometry drifts: the oracle's numbers must be the real error, not zero.
  EXPECT_GT(t_abs, 0.1);
  EXPECT_GT(r_abs, 1.0);
}

const Dataset kDatasets[] = {
    {"carmen/intel.clf.gz", "carmen/intel.relations", 13631, 2984},
    {"carmen/aces.clf.gz", "carmen/aces.relations", 7374, 1279},
};

INSTANTIATE_TEST_SUITE_P(Carmen, RawOdometryRelations, ::testing::ValuesIn(kDatasets),
                         [](const auto& info) { return info.index == 0 ? "intel" : "aces"; });

}  // namespace
}  // namespace slam2d
