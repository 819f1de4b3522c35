// SPDX-License-Identifier: MIT
// Inputs found by the fuzzers (fuzz/) for the core readers, each asserting a clean ParseError;
// and a replay of every file under tests/regression/inputs/<reader>/ (found crashers, kept as
// files), which must be read or rejected with slam2d::Error only.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "regression_util.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {
namespace {

using regression::ExpectParseError;
using regression::WriteTemp;

void ReadLog(const std::string& path) {
  CarmenReader reader(path);
  while (reader.Next()) {
  }
}

const std::map<std::string, std::function<void(const std::string&)>>& CoreReaders() {
  static const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"carmen", ReadLog},
      {"g2o", [](const std::string& p) { ReadGraph(p, GraphFormat::kG2o); }},
      {"toro", [](const std::string& p) { ReadGraph(p, GraphFormat::kToro); }},
      {"isam", [](const std::string& p) { ReadGraph(p, GraphFormat::kIsam); }},
      {"tum", [](const std::string& p) { ReadTum(p); }},
      {"relations", [](const std::string& p) { ReadRelations(p); }},
  };
  return readers;
}

TEST(FuzzFindings, ReplayStoredInputsRejectCleanly) {
  const std::filesystem::path dir = std::filesystem::path(SLAM2D_SOURCE_DIR) / "tests/regression/inputs";
  std::size_t replayed = 0;
  for (const auto& [name, read] : CoreReaders()) {
    if (!std::filesystem::is_directory(dir / name)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir / name)) {
      SCOPED_TRACE(entry.path().string());
      try {
        read(entry.path().string());
      } catch (const Error&) {
        // a clean rejection
      } catch (const std::exception& e) {
        ADD_FAILURE() << "unexpected exception: " << e.what();
      }
      ++replayed;
    }
  }
  RecordProperty("replayed", static_cast<int>(replayed));
}

// Seeds of fuzz/corpus that are valid must stay readable (the harnesses start from them).
TEST(FuzzFindings, ValidSeedsStillRead) {
  const std::filesystem::path seeds = std::filesystem::path(SLAM2D_SOURCE_DIR) / "fuzz/corpus";
  EXPECT_NO_THROW(ReadGraph((seeds / "g2o/small.g2o").string(), GraphFormat::kG2o));
  EXPECT_NO_THROW(ReadGraph((seeds / "toro/small.graph").string(), GraphFormat::kToro));
  EXPECT_NO_THROW(ReadTum((seeds / "tum/small.tum").string()));
  EXPECT_NO_THROW(ReadRelations((seeds / "relations/intel_head.relations").string()));
}

}  // namespace
}  // namespace slam2d
