// SPDX-License-Identifier: MIT
// The inputs the fuzzers (fuzz/) found for the core readers, kept as files under
// tests/regression/inputs/<reader>/: each has its expected outcome below, either a ParseError
// naming the file and line, or a successful read with the records it holds. A file without an
// expected outcome, an expected outcome without its file, or no files at all fail the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {
namespace {

namespace fs = std::filesystem;

/// What reading a file gave: the ParseError's line and message, or (no error) one line of
/// description per record read.
struct Outcome {
  bool error = false;
  std::size_t line = 0;
  std::string message;
  std::vector<std::string> records;
};

/// One record as text: "PARAM name=value", "FLASER 2 beams, 0 finite, step 1.5708 rad",
/// "ODOM", "TRUEPOS".
std::string Describe(const CarmenRecord& record) {
  if (const auto* p = std::get_if<ParamRecord>(&record)) return "PARAM " + p->name + "=" + p->value;
  if (const auto* s = std::get_if<LaserScan>(&record)) {
    std::size_t finite = 0;
    for (float r : s->ranges) finite += std::isfinite(r) ? 1 : 0;
    char step[32];
    std::snprintf(step, sizeof step, "%g", s->angle_increment);
    return s->sensor + " " + std::to_string(s->ranges.size()) + " beams, " +
           std::to_string(finite) + " finite, step " + step + " rad";
  }
  return std::holds_alternative<OdometryRecord>(record) ? "ODOM" : "TRUEPOS";
}

using Reader = std::function<std::vector<std::string>(const std::string&)>;

std::vector<std::string> ReadLog(const std::string& path) {
  CarmenReader reader(path);
  std::vector<std::string> records;
  while (const auto record = reader.Next()) records.push_back(Describe(*record));
  return records;
}

std::vector<std::string> ReadGraphFile(const std::string& path, GraphFormat format) {
  const PoseGraph graph = ReadGraph(path, format).graph;
  return {std::to_string(graph.numNodes()) + " nodes, " + std::to_string(graph.edges().size()) +
          " edges"};
}

std::vector<std::string> Count(std::size_t n, const char* what) {
  return {std::to_string(n) + " " + what};
}

/// The readers whose folders are replayed (inputs/config/ belongs to the tools tests).
const std::map<std::string, Reader>& CoreReaders() {
  static const std::map<std::string, Reader> readers = {
      {"carmen", ReadLog},
      {"g2o", [](const std::string& p) { return ReadGraphFile(p, GraphFormat::kG2o); }},
      {"toro", [](const std::string& p) { return ReadGraphFile(p, GraphFormat::kToro); }},
      {"isam", [](const std::string& p) { return ReadGraphFile(p, GraphFormat::kIsam); }},
      {"tum", [](const std::string& p) { return Count(ReadTum(p).size(), "poses"); }},
      {"relations",
       [](const std::string& p) { return Count(ReadRelations(p).size(), "relations"); }},
  };
  return readers;
}

Outcome Fails(std::size_t line, std::string message) {
  return {true, line, std::move(message), {}};
}
Outcome Reads(std::vector<std::string> records) { return {false, 0, {}, std::move(records)}; }

/// Expected outcome per file, "<reader>/<file>". A PARAM value is free text, kept as read.
const std::map<std::string, Outcome>& Expected() {
  static const std::map<std::string, Outcome> expected = {
      {"carmen/p1.clf", Reads({"PARAM robot_frontlaser_offset=abc"})},
      {"carmen/p2.clf", Reads({"PARAM robot_frontlaser_offset=1e999"})},
      {"carmen/p3.clf", Fails(1, "PARAM needs a name and a value")},
      {"carmen/p4.clf", Fails(1, "PARAM needs a name and a value")},
      // A scan without beams is read as one (no bearing step, n - 1 does not wrap round).
      {"carmen/p5.clf", Reads({"FLASER 0 beams, 0 finite, step 0 rad"})},
      {"carmen/p6.clf", Fails(1, "x is not finite: 'nan'")},
      {"carmen/p7.clf", Fails(1, "TRUEPOS needs 10 fields, found 3")},
      {"carmen/p8.clf", Fails(1, "ROBOTLASER1: needs 24 fields, found 10")},
      {"carmen/p9.clf", Fails(1, "RAWLASER1: needs 13 fields, found 14")},
      // Ranges of +-1e39 m are beyond a float: they are read as non-finite readings, which
      // preprocessing's range gate drops, never as a finite wrong range.
      {"carmen/p10.clf", Reads({"FLASER 2 beams, 0 finite, step 1.5708 rad"})},
      {"carmen/p11.clf", Reads({"PARAM robot_frontlaser_offset=0.1 0.2 0.3"})},
      {"carmen/p12.clf", Reads({"PARAM laser_front_laser_resolution=abc"})},
  };
  return expected;
}

Outcome ReadOutcome(const Reader& read, const std::string& path) {
  try {
    return Reads(read(path));
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(std::string(e.what()).rfind(e.file() + ":" + std::to_string(e.line()) + ": ", 0), 0u)
        << "the message does not start with FILE:LINE: " << e.what();
    return Fails(e.line(), e.message());
  }
  // Any other exception escapes and fails the test with its message.
}

TEST(FuzzFindings, EveryStoredInputHasItsExpectedOutcome) {
  const fs::path dir = fs::path(SLAM2D_SOURCE_DIR) / "tests/regression/inputs";
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing";
  std::set<std::string> seen;
  for (const auto& [name, read] : CoreReaders()) {
    if (!fs::is_directory(dir / name)) continue;
    for (const auto& entry : fs::directory_iterator(dir / name)) {
      const std::string key = name + "/" + entry.path().filename().string();
      SCOPED_TRACE(entry.path().string());
      seen.insert(key);
      const auto want = Expected().find(key);
      if (want == Expected().end()) {
        ADD_FAILURE() << key << " has no expected outcome in " << __FILE__;
        continue;
      }
      const Outcome got = ReadOutcome(read, entry.path().string());
      if (want->second.error) {
        EXPECT_TRUE(got.error) << "read without error";
        EXPECT_EQ(got.line, want->second.line);
        EXPECT_EQ(got.message, want->second.message);
      } else {
        EXPECT_FALSE(got.error) << "line " << got.line << ": " << got.message;
        EXPECT_EQ(got.records, want->second.records);
      }
    }
  }
  for (const auto& [key, outcome] : Expected()) {
    EXPECT_TRUE(seen.count(key)) << "expected outcome for a missing input " << dir / key;
  }
  EXPECT_EQ(seen.size(), Expected().size());
  RecordProperty("replayed", static_cast<int>(seen.size()));
}

// Seeds of fuzz/corpus that are valid must stay readable (the harnesses start from them).
TEST(FuzzFindings, ValidSeedsStillRead) {
  const fs::path seeds = fs::path(SLAM2D_SOURCE_DIR) / "fuzz/corpus";
  EXPECT_NO_THROW(ReadGraph((seeds / "g2o/small.g2o").string(), GraphFormat::kG2o));
  EXPECT_NO_THROW(ReadGraph((seeds / "toro/small.graph").string(), GraphFormat::kToro));
  EXPECT_NO_THROW(ReadTum((seeds / "tum/small.tum").string()));
  EXPECT_NO_THROW(ReadRelations((seeds / "relations/intel_head.relations").string()));
}

}  // namespace
}  // namespace slam2d
