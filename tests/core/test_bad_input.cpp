// SPDX-License-Identifier: MIT
// Every reader names the file and the line of bad input, through one error type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {
namespace {

std::string WriteTemp(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / "slam2d_bad_input";
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

void ReadWholeLog(const std::string& path) {
  CarmenReadOptions options;
  options.flaser_max_range = 80.0;
  CarmenReader reader(path, options);
  while (reader.Next()) {
  }
}

/// Runs `read`, expects a ParseError on `line` whose message contains `needle`.
template <typename F>
void ExpectParseError(F read, const std::string& path, std::size_t line, const std::string& needle) {
  try {
    read(path);
    FAIL() << "no error for " << path;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path + ":" + std::to_string(line) + ": ", 0), 0u) << e.what();
  }
}

const char* kOdom = "ODOM 0 0 0 0 0 0 1.0 host 0.0\n";

TEST(BadCarmen, UnknownRecord) {
  ExpectParseError(ReadWholeLog, WriteTemp("unknown.clf", std::string(kOdom) + "BOGUS 1 2 3\n"), 2,
                   "unknown CARMEN message 'BOGUS'");
}
TEST(BadCarmen, WrongFieldCount) {
  ExpectParseError(ReadWholeLog, WriteTemp("count.clf", std::string(kOdom) + "ODOM 0 0 0 0 0 1.0 host 0.0\n"), 2,
                   "ODOM needs 10 fields, found 9");
}
TEST(BadCarmen, BeamCountDisagreesWithFields) {
  ExpectParseError(ReadWholeLog, WriteTemp("beams.clf", "FLASER 3 1 2 0 0 0 0 0 0 1.0 host 0.0\n"), 1,
                   "needs 14 fields, found 13");
}
TEST(BadCarmen, HugeBeamCountIsRejectedBeforeAllocating) {
  ExpectParseError(ReadWholeLog, WriteTemp("huge.clf", "FLASER 1000000000 1 2 3\n"), 1, "beam count");
}
TEST(BadCarmen, NonNumericField) {
  ExpectParseError(ReadWholeLog, WriteTemp("nonnum.clf", std::string(kOdom) + kOdom + "ODOM 0 x 0 0 0 0 1.0 host 0.0\n"), 3,
                   "y is not a number: 'x'");
}
TEST(BadCarmen, NanWhereNotAllowed) {
  ExpectParseError(ReadWholeLog, WriteTemp("nan.clf", "ODOM 0 0 nan 0 0 0 1.0 host 0.0\n"), 1,
                   "theta is not finite");
}
TEST(BadCarmen, TruncatedLastLine) {
  ExpectParseError(ReadWholeLog, WriteTemp("trunc.clf", std::string(kOdom) + "ODOM 0 0 0 0 0 0 1.0"), 2,
                   "truncated last line");
}
TEST(BadCarmen, MissingFile) {
  ExpectParseError(ReadWholeLog, "/nonexistent/slam2d/log.clf", 0, "cannot open");
}

void ReadG(const std::string& path) { ReadGraph(path); }
TEST(BadGraph, UnknownRecord) {
  ExpectParseError(ReadG, WriteTemp("u.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_XY 1 2 3\n"), 2, "unknown record 'VERTEX_XY'");
}
TEST(BadGraph, WrongFieldCount) {
  ExpectParseError(ReadG, WriteTemp("c.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0\n"), 2, "VERTEX_SE2 needs 4 fields, found 3");
}
TEST(BadGraph, NonNumeric) {
  ExpectParseError(ReadG, WriteTemp("n.g2o", "VERTEX_SE2 0 0 zero 0\n"), 1, "y is not a number");
}
TEST(BadGraph, NanMeasurement) {
  ExpectParseError(ReadG, WriteTemp("nan.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 nan 0 0 1 0 0 1 0 1\n"), 3, "dx is not finite");
}
TEST(BadGraph, EdgeToMissingVertex) {
  ExpectParseError(ReadG, WriteTemp("m.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 5 1 0 0 1 0 0 1 0 1\n"), 4, "missing vertex 5");
}
TEST(BadGraph, NonPositiveDefiniteInformation) {
  ExpectParseError(ReadG, WriteTemp("pd.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n"), 3, "not positive definite");
}
TEST(BadGraph, DuplicateVertex) {
  ExpectParseError(ReadG, WriteTemp("d.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0\n"), 2, "duplicate vertex 0");
}
TEST(BadGraph, HugeNodeId) {
  ExpectParseError(ReadG, WriteTemp("id.g2o", "VERTEX_SE2 9223372036854775807 0 0 0\n"), 1, "node id");
}
TEST(BadGraph, TruncatedLastLine) {
  ExpectParseError(ReadG, WriteTemp("t.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0"), 2, "truncated last line");
}
TEST(BadGraph, EmptyFile) { ExpectParseError(ReadG, WriteTemp("e.g2o", ""), 0, "empty graph"); }

void ReadT(const std::string& path) { ReadTum(path); }
TEST(BadTum, WrongFieldCount) {
  ExpectParseError(ReadT, WriteTemp("a.tum", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"), 3, "8 fields");
}
TEST(BadTum, NonUnitQuaternion) {
  ExpectParseError(ReadT, WriteTemp("q.tum", "1 0 0 0 0 0 0 2\n"), 1, "quaternion");
}
TEST(BadTum, InfStamp) { ExpectParseError(ReadT, WriteTemp("i.tum", "inf 0 0 0 0 0 0 1\n"), 1, "stamp is not finite"); }

void ReadR(const std::string& path) { ReadRelations(path); }
TEST(BadRelations, WrongFieldCount) {
  ExpectParseError(ReadR, WriteTemp("r.relations", "1 2 0 0 0 0 0 0\n1 2 0 0 0 0 0\n"), 2, "8 fields");
}
TEST(BadRelations, NonNumeric) {
  ExpectParseError(ReadR, WriteTemp("n.relations", "1 2 0 0 0 0 0 abc\n"), 1, "yaw is not a number");
}

TEST(BadLine, OverlongLineIsAnErrorNotUnboundedMemory) {
  const std::string path = WriteTemp("long.txt", std::string(1 << 16, 'x') + "\n");
  LineReader reader(path, 1024);
  std::string line;
  try {
    reader.Next(line);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("longer than 1024"), std::string::npos);
  }
}

}  // namespace
}  // namespace slam2d
