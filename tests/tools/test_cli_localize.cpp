// SPDX-License-Identifier: MIT
// slam2d run's session file and slam2d localize end to end: outputs, exit codes, messages.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "file_bytes.h"
#include "run_slam2d.h"
#include "slam2d/core/trajectory.h"

namespace {

using slam2d::testing::ReadBytes;
using slam2d::testing::WriteBytes;

namespace fs = std::filesystem;
using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

/// A short office log mapped once, shared by the tests (simulate + run, ~1 s).
class LocalizeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("slam2d_cli_localize_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    const RunResult sim = RunSlam2d("simulate --world office --seed 9 --max-scans 300 -o " +
                                    (*dir_ / "office").string());
    ASSERT_EQ(sim.code, 0) << sim.output;
    const RunResult run = RunSlam2d("run " + Log("office").string() + " -o " +
                                    (*dir_ / "run").string() + " --no-map");
    ASSERT_EQ(run.code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path Log(const std::string& name) { return *dir_ / name / "log.clf.gz"; }
  static fs::path SessionFile() { return *dir_ / "run" / "session.slam2d"; }
  static RunResult Localize(const fs::path& session, const fs::path& log, const std::string& out) {
    return RunSlam2d("localize " + session.string() + " " + log.string() + " -o " +
                     (*dir_ / out).string());
  }
  static fs::path* dir_;
};
fs::path* LocalizeCli::dir_ = nullptr;

TEST_F(LocalizeCli, TheMappedLogLocalisesInItsOwnSession) {
  const RunResult r = Localize(SessionFile(), Log("office"), "self");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadBytes(*dir_ / "self" / "report.json"));
  EXPECT_EQ(j["scans"], 300);
  EXPECT_GE(j["localised"].get<int>(), 250) << j.dump(2);
  ASSERT_GE(j["events"].size(), 1u);
  EXPECT_EQ(j["events"][0]["event"], "initialised");
  // Its poses are the run's own (the map frame is the run's), to within centimetres.
  const slam2d::Trajectory loc = slam2d::ReadTum((*dir_ / "self" / "trajectory.tum").string());
  const slam2d::Trajectory run = slam2d::ReadTum((*dir_ / "run" / "trajectory.tum").string());
  EXPECT_EQ(loc.size(), j["localised"].get<std::size_t>());
  std::size_t k = 0;
  for (const slam2d::StampedPose& p : loc) {
    while (k < run.size() && run[k].timestamp < p.timestamp) ++k;
    ASSERT_LT(k, run.size());
    EXPECT_LT((run[k].pose.translation() - p.pose.translation()).norm(), 0.1) << p.timestamp;
  }
}

TEST_F(LocalizeCli, TheConfigFileSetsTheLocaliser) {
  // The printed defaults, read back, localise exactly as no config does.
  const RunResult printed = RunSlam2d("localize --print-config");
  ASSERT_EQ(printed.code, 0) << printed.output;
  EXPECT_NE(printed.output.find("\nlocalization:\n"), std::string::npos);
  EXPECT_NE(printed.output.find("\nlocalization_icp:\n"), std::string::npos);
  const fs::path defaults = *dir_ / "defaults.yaml";
  WriteBytes(defaults, printed.output);
  const auto localize_with = [&](const fs::path& config, const std::string& out) {
    return RunSlam2d("localize " + SessionFile().string() + " " + Log("office").string() +
                     " -o " + (*dir_ / out).string() + " --config " + config.string());
  };
  const RunResult plain = Localize(SessionFile(), Log("office"), "plain");
  ASSERT_EQ(plain.code, 0) << plain.output;
  const RunResult same = localize_with(defaults, "with_defaults");
  ASSERT_EQ(same.code, 0) << same.output;
  EXPECT_EQ(ReadBytes(*dir_ / "with_defaults" / "trajectory.tum"),
            ReadBytes(*dir_ / "plain" / "trajectory.tum"));
  // A global search that must score 1 places nothing: no scan is localised.
  const fs::path strict = *dir_ / "strict.yaml";
  WriteBytes(strict, "localization:\n  global_min_score: 1\n");
  const RunResult none = localize_with(strict, "strict_out");
  EXPECT_EQ(none.code, 1) << none.output;
  const nlohmann::json j = nlohmann::json::parse(ReadBytes(*dir_ / "strict_out" / "report.json"));
  EXPECT_EQ(j["localised"], 0);
  // A value out of its range names the file, the line and the key.
  const fs::path bad = *dir_ / "bad.yaml";
  WriteBytes(bad, "localization:\n  lost_after: 0\n");
  const RunResult refused = localize_with(bad, "bad_out");
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.output.find("bad.yaml:2"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("localization.lost_after"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(*dir_ / "bad_out"));
}

TEST_F(LocalizeCli, ALogOfAnotherLaserIsRefused) {
  const RunResult sim =
      RunSlam2d("simulate --world office --seed 9 --max-scans 5 --beams 361 -o " +
                (*dir_ / "fine").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  const RunResult r = Localize(SessionFile(), Log("fine"), "fine_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("its laser differs from the one"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("181 beams, the log's 361"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(*dir_ / "fine_out" / "report.json"));
}

TEST_F(LocalizeCli, ALogThatNeverOverlapsTheMapExitsNonZero) {
  const RunResult sim = RunSlam2d("simulate --world corridor --seed 2 --max-scans 40 -o " +
                                  (*dir_ / "corridor").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  const RunResult r = Localize(SessionFile(), Log("corridor"), "corridor_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("no scan of"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadBytes(*dir_ / "corridor_out" / "report.json"));
  EXPECT_EQ(j["not_localised"], 40);
  EXPECT_EQ(j["localised"], 0);
}

TEST_F(LocalizeCli, ANewerOrDamagedSessionIsAClearError) {
  std::string bytes = ReadBytes(SessionFile());
  ASSERT_GT(bytes.size(), 100u);
  // Version 2, with the header's checksum made right: refused as newer, not as damaged.
  std::string newer = bytes;
  const std::uint32_t version = 2;
  std::memcpy(newer.data() + 8, &version, 4);
  const auto crc =
      static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(newer.data()), 16));
  std::memcpy(newer.data() + 16, &crc, 4);
  WriteBytes(*dir_ / "newer.slam2d", newer);
  RunResult r = Localize(*dir_ / "newer.slam2d", Log("office"), "newer_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("newer.slam2d:0: byte 0, section header: format version 2"),
            std::string::npos)
      << r.output;
  WriteBytes(*dir_ / "short.slam2d", bytes.substr(0, bytes.size() / 2));
  r = Localize(*dir_ / "short.slam2d", Log("office"), "short_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("short.slam2d:0: byte "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
}

}  // namespace
