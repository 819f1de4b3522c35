// SPDX-License-Identifier: MIT
// slam2d run --resume and slam2d merge end to end on the shipped office logs (two tours from
// different starts, other seeds): outputs, both tours in one frame against the truth, exit
// codes and messages.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_slam2d.h"
#include "shared_data.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/trajectory_errors.h"

namespace {

namespace fs = std::filesystem;
using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;
using slam2d::testing::SourcePath;

/// data/office and data/office_b mapped once, shared by the tests.
class ReuseCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("slam2d_cli_merge_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    for (const std::string name : {"office", "office_b"}) {
      const RunResult run = RunSlam2d("run " + SourcePath("data/" + name + "/log.clf.gz").string() +
                                      " -o " + (*dir_ / name).string() + " --no-map");
      ASSERT_EQ(run.code, 0) << run.output;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string SessionOf(const std::string& name) {
    return (*dir_ / name / "session.slam2d").string();
  }
  static fs::path* dir_;
};
fs::path* ReuseCli::dir_ = nullptr;

TEST_F(ReuseCli, TwoOfficeRunsMergeIntoOneFrameTheTruthAgreesWith) {
  const fs::path out = *dir_ / "merged";
  const RunResult r = RunSlam2d("merge " + SessionOf("office") + " " + SessionOf("office_b") +
                                " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"session.slam2d", "graph.g2o", "keyframes_a.tum", "keyframes_b.tum",
                        "map.pgm", "map.yaml", "map.png", "report.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_GE(j["inter_session_closures"].get<int>(), 20) << j.dump(2);
  EXPECT_GE(j["placements_agreeing"].get<int>(), 3);
  // Both tours' keyframes, one rigid alignment to the truth (each log's ground truth is in
  // the world frame; their stamps do not overlap).
  slam2d::Trajectory estimate = slam2d::ReadTum((out / "keyframes_a.tum").string());
  const slam2d::Trajectory b = slam2d::ReadTum((out / "keyframes_b.tum").string());
  estimate.insert(estimate.end(), b.begin(), b.end());
  slam2d::Trajectory truth = slam2d::ReadTum(SourcePath("data/office/groundtruth.tum").string());
  const slam2d::Trajectory truth_b =
      slam2d::ReadTum(SourcePath("data/office_b/groundtruth.tum").string());
  truth.insert(truth.end(), truth_b.begin(), truth_b.end());
  const slam2d::AteResult ate = slam2d::ComputeAte(estimate, truth);
  EXPECT_EQ(ate.pairs.size(), estimate.size());
  EXPECT_LT(ate.translation.rmse, 0.05);
  // The merged session is a session: the second log localises in it.
  const RunResult loc = RunSlam2d("localize " + (out / "session.slam2d").string() + " " +
                                  SourcePath("data/office_b/log.clf.gz").string() + " -o " +
                                  (*dir_ / "localized").string());
  EXPECT_EQ(loc.code, 0) << loc.output;
}

/// Both logs' ground truths, one file (each is in the world frame; their stamps do not overlap).
fs::path BothTruths(const fs::path& dir) {
  const fs::path both = dir / "truth_both.tum";
  slam2d::Trajectory truth = slam2d::ReadTum(SourcePath("data/office/groundtruth.tum").string());
  const slam2d::Trajectory b = slam2d::ReadTum(SourcePath("data/office_b/groundtruth.tum").string());
  truth.insert(truth.end(), b.begin(), b.end());
  slam2d::WriteTum(both.string(), truth);
  return both;
}

TEST_F(ReuseCli, RunResumeContinuesTheMapWithClosuresToItsKeyframes) {
  const fs::path out = *dir_ / "resumed";
  const RunResult r = RunSlam2d("run " + SourcePath("data/office_b/log.clf.gz").string() +
                                " --resume " + SessionOf("office") + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"trajectory.tum", "graph.g2o", "keyframes.tum", "session.slam2d", "map.pgm",
                        "map.yaml", "map.png", "report.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("resume")) << j.dump(2);
  EXPECT_LE(j["resume"]["start_scan"].get<int>(), 20);
  EXPECT_GE(j["resume"]["closures_to_session"].get<int>(), 50);
  // One graph: the session's keyframes and the new ones.
  std::ifstream kin(*dir_ / "office" / "report.json");
  const nlohmann::json a = nlohmann::json::parse(kin);
  EXPECT_GT(j["keyframes"].get<int>(), a["keyframes"].get<int>());
  EXPECT_EQ(j["resume"]["session_keyframes"], a["keyframes"]);
  // The new log's trajectory and every loop closure, old to new included, against the truth.
  const RunResult e =
      RunSlam2d("eval " + out.string() + " --gt " + BothTruths(*dir_).string() + " --json");
  ASSERT_EQ(e.code, 0) << e.output;
  const nlohmann::json ev = nlohmann::json::parse(e.output);
  EXPECT_LT(ev["ate"]["translation_m"]["rmse"].get<double>(), 0.02) << ev.dump(2);
  EXPECT_EQ(ev["loop_closures"]["correct"], ev["loop_closures"]["scored"]) << ev.dump(2);
  // The trajectory is in the session's map frame: the rigid fit to the truth is the one of
  // office's map frame, whose first pose is (1, 1, 0) in the world, not office_b's start
  // (19.5, 1, 90 deg), within the session's own error.
  const slam2d::AteResult ate =
      slam2d::ComputeAte(slam2d::ReadTum((out / "trajectory.tum").string()),
                         slam2d::ReadTum(SourcePath("data/office_b/groundtruth.tum").string()));
  EXPECT_LT(ate.translation.rmse, 0.02);
  EXPECT_LT((ate.T_gt_est.translation() - Eigen::Vector2d(1.0, 1.0)).norm(), 0.05);
  EXPECT_LT(std::abs(ate.T_gt_est.theta()), 0.005);
}

TEST_F(ReuseCli, RunResumeOfALogOutsideTheMapIsAnErrorAndWritesNothing) {
  const RunResult sim = RunSlam2d("simulate --world corridor --seed 3 --max-scans 60 -o " +
                                  (*dir_ / "corridor_short").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  const fs::path out = *dir_ / "resumed_outside";
  const RunResult r = RunSlam2d("run " + (*dir_ / "corridor_short" / "log.clf.gz").string() +
                                " --resume " + SessionOf("office") + " -o " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("was localised in"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReuseCli, ASessionThatNeverOverlapsIsAnErrorAndWritesNothing) {
  const RunResult sim = RunSlam2d("simulate --world corridor --seed 2 --max-scans 600 -o " +
                                  (*dir_ / "corridor").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  const RunResult run = RunSlam2d("run " + (*dir_ / "corridor" / "log.clf.gz").string() + " -o " +
                                  (*dir_ / "corridor_run").string() + " --no-map");
  ASSERT_EQ(run.code, 0) << run.output;
  const fs::path out = *dir_ / "never";
  const RunResult r = RunSlam2d("merge " + SessionOf("office") + " " +
                                (*dir_ / "corridor_run" / "session.slam2d").string() + " -o " +
                                out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("B does not overlap A's map"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ReuseCli, ADamagedSessionIsAClearError) {
  std::ifstream in(SessionOf("office_b"), std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string cut = bytes.str().substr(0, bytes.str().size() / 2);
  const fs::path damaged = *dir_ / "damaged.slam2d";
  std::ofstream(damaged, std::ios::binary) << cut;
  const RunResult r = RunSlam2d("merge " + SessionOf("office") + " " + damaged.string() + " -o " +
                                (*dir_ / "damaged_out").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("damaged.slam2d:0: byte"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(*dir_ / "damaged_out"));
}

}  // namespace
