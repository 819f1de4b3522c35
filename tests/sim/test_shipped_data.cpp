// SPDX-License-Identifier: MIT
// The datasets in data/ are exactly what the simulator makes from their recorded seeds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "file_bytes.h"
#include "shared_data.h"
#include "slam2d/core/line_reader.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d::sim {
namespace {

using slam2d::testing::ReadBytes;

/// One shipped dataset; keep in sync with data/README.md.
struct Shipped {
  const char* dir;
  const char* world;
  std::uint64_t seed;
  double rate_hz;
  std::size_t start_index = 0;  ///< --start-index
  double start_time = 0.0;      ///< --start-time (0 = the default)
  std::size_t max_scans = 0;    ///< --max-scans
};
constexpr Shipped kShipped[] = {
    {"office", "office", 1, 10.0},
    {"corridor", "corridor", 2, 10.0},
    {"building", "building", 3, 5.0},
    {"office_b", "office", 4, 10.0, 18, 200000000.0, 1500},
};

/// Decompressed text (LineReader inflates gzip).
std::string Text(const std::filesystem::path& p) {
  LineReader lines(p.string());
  std::string line, out;
  while (lines.Next(line)) out += line + "\n";
  return out;
}

class ShippedData : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedData, RegeneratesByteForByte) {
  const Shipped d = GetParam();
  const std::filesystem::path shipped = testing::SourcePath(std::string("data/") + d.dir);
  ASSERT_TRUE(std::filesystem::exists(shipped / "log.clf.gz")) << shipped;
  // What `slam2d simulate --world W --seed S --rate R -o DIR` does.
  SimulationOptions o;
  o.seed = d.seed;
  o.motion.rate_hz = d.rate_hz;
  o.max_scans = d.max_scans;
  if (d.start_time > 0.0) o.start_time = d.start_time;
  const LidarOptions flaser = FlaserLidar(o.lidar.beams, o.lidar.max_range);
  o.lidar.angle_min = flaser.angle_min;
  o.lidar.angle_increment = flaser.angle_increment;
  const World world = TourFrom(BuiltinWorld(d.world), d.start_index);
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("slam2d_shipped_" + std::to_string(::getpid()) + "_" + d.dir);
  OutputOptions output;
  output.header_comment = DescribeSimulation(world.name, o);
  // What the command appends for a tour started elsewhere.
  if (d.start_index != 0) output.header_comment += " start_index=" + std::to_string(d.start_index);
  if (d.start_time > 0.0) {
    char t[64];
    std::snprintf(t, sizeof t, " start_time=%.6f", d.start_time);
    output.header_comment += t;
  }
  WriteSimulation(out.string(), world, Simulate(world, o), o, output);
  for (const char* f : {"groundtruth.tum", "relations", "groundtruth_map.pgm",
                        "groundtruth_map.yaml", "world.txt"}) {
    EXPECT_TRUE(ReadBytes(out / f) == ReadBytes(shipped / f))
        << d.dir << "/" << f << " differs from a fresh simulation";
  }
  // The log is compared decompressed: other zlib versions may compress the same text differently.
  EXPECT_TRUE(Text(out / "log.clf.gz") == Text(shipped / "log.clf.gz"))
      << d.dir << "/log.clf.gz differs";
  std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Data, ShippedData, ::testing::ValuesIn(kShipped),
                         [](const ::testing::TestParamInfo<Shipped>& i) {
                           return std::string(i.param.dir);
                         });

}  // namespace
}  // namespace slam2d::sim
