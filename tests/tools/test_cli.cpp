// SPDX-License-Identifier: MIT
// The slam2d command end to end: outputs, exit codes, messages.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "run_slam2d.h"
#include "shared_data.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/eval/loop_closure_quality.h"
#include "slam2d/core/pose2.h"
#include "slam2d/core/trajectory.h"

namespace {

namespace fs = std::filesystem;

using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("slam2d_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json ParseJson(const std::string& output) {
  return nlohmann::json::parse(output.substr(output.find('{')));
}

TEST(Cli, RunWritesEveryOutputAndTheReportIsComplete) {
  const fs::path out = TempDir("run");
  // The first 600 scans of the shipped office log keep the test fast.
  const fs::path log = out / "short.clf";
  {
    std::ostringstream cmd;
    cmd << "gzip -dc " << slam2d::testing::SourcePath("data/office/log.clf.gz") << " | head -n 1300 > " << log;
    ASSERT_EQ(std::system(cmd.str().c_str()), 0);
  }
  const RunResult r = RunSlam2d("run " + log.string() + " -o " + (out / "result").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"trajectory.tum", "graph.g2o", "keyframes.tum", "map.pgm", "map.yaml",
                        "map.png", "map_consistency.png", "report.json"}) {
    EXPECT_TRUE(fs::exists(out / "result" / f)) << f;
  }
  std::ifstream in(out / "result" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_FALSE(report["partial"].get<bool>());
  EXPECT_GT(report["scans"].get<int>(), 500);
  EXPECT_GT(report["keyframes"].get<int>(), 10);
  EXPECT_GT(report["real_time_factor"].get<double>(), 1.0);
  for (const char* key : {"loop_closures", "time_s", "reoptimizations", "peak_memory_mb", "warnings"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  // The degraded-input counters, all zero on a clean simulated log.
  EXPECT_EQ(report["input_issues"]["time_gaps"].get<int>(), 0);
  EXPECT_LT(report["input_issues"]["longest_time_gap_s"].get<double>(), 1.0);
  EXPECT_EQ(report["tracking"]["scans_with_few_returns"].get<int>(), 0);
  EXPECT_TRUE(report["tracking"].contains("moved_points_left_out"));
  // No temporary files left beside the outputs.
  for (const auto& e : fs::directory_iterator(out / "result")) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  // The trajectory scores against the log's own ground truth.
  const RunResult ev = RunSlam2d("eval " + (out / "result").string() + " --gt " +
                        slam2d::testing::SourcePath("data/office/groundtruth.tum").string() + " --json");
  EXPECT_EQ(ev.code, 0) << ev.output;
  EXPECT_NE(ev.output.find("\"ate\""), std::string::npos);
  // The map's check of itself, run again from the files the run wrote and its log, finds what
  // the run found (the poses read back are rounded to 9 digits: the counts may differ by a few).
  const nlohmann::json& mc = report["map_consistency"];
  ASSERT_TRUE(mc.is_object());
  EXPECT_TRUE(mc["regions"].empty());
  EXPECT_EQ(mc["score"].get<double>(), 1.0);
  const RunResult check = RunSlam2d("eval --map-check " + (out / "result").string() + " --json");
  ASSERT_EQ(check.code, 0) << check.output;
  const nlohmann::json again = ParseJson(check.output)["map_consistency"];
  EXPECT_EQ(again["log"].get<std::string>(), log.string());
  EXPECT_EQ(again["regions"].size(), mc["regions"].size());
  EXPECT_NEAR(again["endpoints_tested"].get<double>(), mc["endpoints_tested"].get<double>(),
              0.001 * mc["endpoints_tested"].get<double>() + 2);
  // A directory that is not a run's is named in the error.
  const RunResult bad = RunSlam2d("eval --map-check " + (out / "nothing").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find((out / "nothing").string()), std::string::npos) << bad.output;
}

TEST(Cli, EvalScoresARunsLoopClosuresAsTheLibraryDoes) {
  const fs::path out = TempDir("loops");
  const auto data = slam2d::testing::SourcePath("data/office");
  const std::string gt = (data / "groundtruth.tum").string();
  const RunResult r = RunSlam2d("run " + (data / "log.clf.gz").string() + " -o " + (out / "run").string() + " --no-map");
  ASSERT_EQ(r.code, 0) << r.output;
  const RunResult ev = RunSlam2d("eval " + (out / "run").string() + " --gt " + gt + " --json");
  ASSERT_EQ(ev.code, 0) << ev.output;
  const nlohmann::json lc = ParseJson(ev.output)["loop_closures"];
  ASSERT_TRUE(lc.is_object()) << ev.output;
  EXPECT_GT(lc["closures"].get<int>(), 0);

  // The library on the same files: graph.g2o stamped from keyframes.tum (node-id order).
  slam2d::PoseGraph graph = slam2d::ReadGraph((out / "run" / "graph.g2o").string()).graph;
  const slam2d::Trajectory keyframes = slam2d::ReadTum((out / "run" / "keyframes.tum").string());
  ASSERT_EQ(keyframes.size(), graph.numNodes());
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    slam2d::Node& n = graph.node(slam2d::NodeId(static_cast<std::int64_t>(k)));
    EXPECT_TRUE(n.pose.isApprox(keyframes[k].pose, 1e-6)) << k;
    n.timestamp = keyframes[k].timestamp;
  }
  const slam2d::LoopClosureQuality q = slam2d::EvaluateLoopClosures(graph, slam2d::ReadTum(gt));
  EXPECT_EQ(lc["closures"].get<std::size_t>(), q.closures);
  EXPECT_EQ(lc["scored"].get<std::size_t>(), q.scored);
  EXPECT_EQ(lc["correct"].get<std::size_t>(), q.correct);
  EXPECT_EQ(lc["partial"].get<std::size_t>(), q.partial);
  EXPECT_EQ(lc["revisits"].get<std::size_t>(), q.revisits);
  EXPECT_DOUBLE_EQ(lc["precision"].get<double>(), q.precision);
  EXPECT_DOUBLE_EQ(lc["keyframe_recall"].get<double>(), q.keyframe_recall);
  EXPECT_DOUBLE_EQ(lc["revisit_recall"].get<double>(), q.revisit_recall);
  const RunResult text = RunSlam2d("eval " + (out / "run").string() + " --gt " + gt);
  EXPECT_NE(text.output.find("loop closures vs"), std::string::npos) << text.output;

  // keyframes.tum with a node too few is a clear error naming it; without it, a note.
  const fs::path kf = out / "run" / "keyframes.tum";
  ASSERT_EQ(std::system(("head -n -1 " + kf.string() + " > " + kf.string() + ".short && mv " +
                         kf.string() + ".short " + kf.string()).c_str()), 0);
  const RunResult bad = RunSlam2d("eval " + (out / "run").string() + " --gt " + gt + " --json");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.output.find(kf.string() + ": " + std::to_string(graph.numNodes() - 1) + " poses"),
            std::string::npos) << bad.output;
  fs::remove(kf);
  const RunResult old = RunSlam2d("eval " + (out / "run").string() + " --gt " + gt + " --json");
  EXPECT_EQ(old.code, 0) << old.output;
  EXPECT_NE(old.output.find("no keyframes.tum"), std::string::npos) << old.output;
  EXPECT_FALSE(ParseJson(old.output).contains("loop_closures"));
}

/// A hand-made run: 20 keyframes 2 m apart round a 10 m square (heading along the way), then
/// 8 more retracing its first 8 poses 0.1 m to the left, 1 s apart. Odometry edges are exact.
std::vector<slam2d::Pose2> SquareLapPoses() {
  std::vector<slam2d::Pose2> poses;
  const double quarter = 1.5707963267948966;
  const slam2d::Pose2 corners[4] = {
      {0, 0, 0}, {10, 0, quarter}, {10, 10, 2 * quarter}, {0, 10, -quarter}};
  for (int k = 0; k < 20; ++k) poses.push_back(corners[k / 5] * slam2d::Pose2(2.0 * (k % 5), 0, 0));
  for (int k = 0; k < 8; ++k) poses.push_back(poses[k] * slam2d::Pose2(0.0, 0.1, 0.0));
  return poses;
}

std::string G2oEdge(int from, int to, const slam2d::Pose2& z, double info_x) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "EDGE_SE2 %d %d %.12f %.12f %.12f %g 0 0 100 0 100\n", from, to,
                z.x(), z.y(), z.theta(), info_x);
  return buf;
}

TEST(Cli, EvalScoresHandMadeLoopClosuresExactly) {
  const fs::path dir = TempDir("hand_loops");
  fs::create_directories(dir / "run");
  const std::vector<slam2d::Pose2> poses = SquareLapPoses();
  slam2d::Trajectory stamped;
  std::string g2o;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    stamped.push_back({10.0 + static_cast<double>(k), poses[k]});
    char buf[160];
    std::snprintf(buf, sizeof buf, "VERTEX_SE2 %zu %.12f %.12f %.12f\n", k, poses[k].x(),
                  poses[k].y(), poses[k].theta());
    g2o += buf;
  }
  const auto truth = [&](int a, int b) { return poses[a].between(poses[b]); };
  for (int k = 0; k + 1 < static_cast<int>(poses.size()); ++k)
    g2o += G2oEdge(k, k + 1, truth(k, k + 1), 100);
  // Five closures, each against the exact relative pose: exact, right (0 -> 20); 5 m off along
  // an axis its information leaves free (std 100 m): right, partial (1 -> 21); 0.5 m off
  // sideways: wrong (3 -> 23); 0.14 m and 0.02 rad off: right (7 -> 27); 0.1 rad off: wrong
  // (0 -> 10). Against the 0.3 m / 3 degree tolerances, precision 3/5.
  g2o += G2oEdge(0, 20, truth(0, 20), 100);
  g2o += G2oEdge(1, 21, truth(1, 21) * slam2d::Pose2(5.0, 0.0, 0.0), 1e-4);
  g2o += G2oEdge(3, 23, truth(3, 23) * slam2d::Pose2(0.0, 0.5, 0.0), 100);
  g2o += G2oEdge(7, 27, truth(7, 27) * slam2d::Pose2(0.1, -0.1, 0.02), 100);
  g2o += G2oEdge(0, 10, truth(0, 10) * slam2d::Pose2(0.0, 0.0, 0.1), 100);
  std::ofstream(dir / "run" / "graph.g2o") << g2o;
  slam2d::WriteTum((dir / "run" / "keyframes.tum").string(), stamped);
  slam2d::WriteTum((dir / "run" / "trajectory.tum").string(), stamped);
  slam2d::WriteTum((dir / "gt.tum").string(), stamped);

  const RunResult ev = RunSlam2d("eval " + (dir / "run").string() + " --gt " +
                                 (dir / "gt.tum").string() + " --json");
  ASSERT_EQ(ev.code, 0) << ev.output;
  const nlohmann::json lc = ParseJson(ev.output)["loop_closures"];
  ASSERT_TRUE(lc.is_object()) << ev.output;
  EXPECT_EQ(lc["closures"].get<int>(), 5);
  EXPECT_EQ(lc["scored"].get<int>(), 5);
  EXPECT_EQ(lc["correct"].get<int>(), 3);
  EXPECT_EQ(lc["partial"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(lc["precision"].get<double>(), 0.6);
  ASSERT_EQ(lc["incorrect"].size(), 2u) << lc.dump();
  EXPECT_EQ(lc["incorrect"][0]["from"].get<int>(), 3);
  EXPECT_NEAR(lc["incorrect"][0]["translation_error_m"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(lc["incorrect"][1]["to"].get<int>(), 10);
  EXPECT_NEAR(lc["incorrect"][1]["rotation_error_deg"].get<double>(),
              0.1 * 180.0 / std::numbers::pi, 1e-9);
  // Recall: keyframes 20..27 each revisit one first-lap keyframe 0.1 m away (a different one
  // each, so 8 revisits); correct closures end at 20, 21 and 27, and within +-2 keyframes of
  // one lie all but 24 (22..26 holds none): 7/8.
  EXPECT_EQ(lc["revisit_keyframes"].get<int>(), 8);
  EXPECT_EQ(lc["recalled_keyframes"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(lc["keyframe_recall"].get<double>(), 0.875);
  EXPECT_EQ(lc["revisits"].get<int>(), 8);
  EXPECT_DOUBLE_EQ(lc["revisit_recall"].get<double>(), 0.875);
}

TEST(Cli, OfficeMapFromGroundTruthPosesMatchesTheTrueRaster) {
  const fs::path out = TempDir("map");
  const auto data = slam2d::testing::SourcePath("data/office");
  const RunResult m = RunSlam2d("map " + (data / "log.clf.gz").string() + " " + (data / "groundtruth.tum").string() +
                                " -o " + (out / "gt").string() + " --no-png");
  ASSERT_EQ(m.code, 0) << m.output;
  const RunResult e = RunSlam2d("eval --map " + (out / "gt.yaml").string() + " --map-gt " +
                                (data / "groundtruth_map.yaml").string() + " --json");
  ASSERT_EQ(e.code, 0) << e.output;
  const nlohmann::json j = nlohmann::json::parse(e.output.substr(e.output.find('{')));
  // Stated thresholds; measured 2026-12-13: precision 1.0, observed recall 0.979, free 0.998.
  EXPECT_GE(j["map"]["precision"].get<double>(), 0.9);
  EXPECT_GE(j["map"]["recall_observed"].get<double>(), 0.9);
  EXPECT_GE(j["map"]["free_correct"].get<double>(), 0.95);
}

TEST(Cli, PrintConfigListsEveryParameter) {
  const RunResult r = RunSlam2d("run --print-config");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("max_candidates"), std::string::npos);
  EXPECT_NE(r.output.find("# "), std::string::npos);
}

TEST(Cli, BadInputExitsNonZeroNamingFileAndLine) {
  const fs::path dir = TempDir("bad");
  const fs::path log = dir / "bad.clf";
  std::ofstream(log) << "ODOM 0 0 0 0 0 0 1.0 h 0\nODOM 0 0 zero 0 0 0 1.1 h 0\n";
  const RunResult info = RunSlam2d("info " + log.string());
  EXPECT_EQ(info.code, 1);
  EXPECT_NE(info.output.find(log.string() + ":2:"), std::string::npos) << info.output;
  const RunResult strict = RunSlam2d("run " + log.string() + " -o " + (dir / "o").string() + " --strict");
  EXPECT_EQ(strict.code, 1);
  EXPECT_NE(strict.output.find(":2:"), std::string::npos) << strict.output;
  const RunResult lenient = RunSlam2d("run " + log.string() + " -o " + (dir / "o2").string());
  EXPECT_EQ(lenient.code, 1);  // skips the bad line, then: no laser records
  EXPECT_NE(lenient.output.find("no laser records"), std::string::npos) << lenient.output;
  EXPECT_FALSE(fs::exists(dir / "o2" / "trajectory.tum"));
}

TEST(Cli, SimulateAddsAFollowerAndRejectsOneInsideTheSensor) {
  const fs::path dir = TempDir("follower");
  const RunResult r = RunSlam2d("simulate --world corridor -o " + (dir / "w").string() +
                                " --follower 1.2,0.6 --follower-after 5 --no-gzip");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(dir / "w" / "log.clf");
  std::string header, line;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) header += line;
  EXPECT_NE(header.find("follower=1.2,0.6 follower_after=5"), std::string::npos) << header;
  const RunResult bad =
      RunSlam2d("simulate --world corridor -o " + (dir / "bad").string() + " --follower 0.1,0");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("--follower X,Y must be"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad" / "log.clf.gz"));
}

TEST(Cli, OptimizeWritesAGraph) {
  const fs::path dir = TempDir("opt");
  std::ofstream(dir / "loop.g2o") << "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1.1 0 0\nVERTEX_SE2 2 1 1.2 1.6\n"
                                     "EDGE_SE2 0 1 1 0 0 100 0 0 100 0 100\nEDGE_SE2 1 2 0 1 1.5708 100 0 0 100 0 100\n"
                                     "EDGE_SE2 0 2 1 1 1.5708 100 0 0 100 0 100\n";
  const RunResult r = RunSlam2d("optimize " + (dir / "loop.g2o").string() + " -o " + (dir / "out.g2o").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out.g2o"));
  const RunResult missing = RunSlam2d("optimize " + (dir / "none.g2o").string() + " -o " + (dir / "x.g2o").string());
  EXPECT_NE(missing.code, 0);
  // The default factorisation is the block one; CHOLMOD's reaches the same chi2.
  EXPECT_NE(r.output.find("block 3x3"), std::string::npos) << r.output;
  const RunResult cholmod = RunSlam2d("optimize " + (dir / "loop.g2o").string() + " -o " +
                                      (dir / "out2.g2o").string() + " --factor simplicial");
  ASSERT_EQ(cholmod.code, 0) << cholmod.output;
  EXPECT_NE(cholmod.output.find("CHOLMOD simplicial"), std::string::npos) << cholmod.output;
  const auto final_chi2 = [](const std::string& out) {
    return std::stod(out.substr(out.find("final chi2 ") + 11));
  };
  EXPECT_NEAR(final_chi2(r.output), final_chi2(cholmod.output), 1e-9);
  const RunResult bad = RunSlam2d("optimize " + (dir / "loop.g2o").string() + " -o " +
                                  (dir / "out3.g2o").string() + " --factor fast");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("--factor: 'fast' is not auto, block"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "out3.g2o"));
}

}  // namespace
