// SPDX-License-Identifier: MIT
// The command line's conventions: run --sensor, defaults in --help, -o/--output everywhere,
// the real-time factor "n/a" when the stamps give no duration, and the global --quiet and
// --verbose flags.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_slam2d.h"
#include "slam2d/core/trajectory.h"

namespace {

namespace fs = std::filesystem;
using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("slam2d_cli_options_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A 60-scan simulated corridor log (CARMEN, not compressed) in `dir`/sim.
fs::path SimulatedLog(const fs::path& dir) {
  const RunResult r = RunSlam2d("simulate --world corridor --max-scans 60 --no-gzip -q -o " +
                                (dir / "sim").string());
  EXPECT_EQ(r.code, 0) << r.output;
  return dir / "sim" / "log.clf";
}

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The log with each laser line passed through `edit` (its fields; return false to drop it).
fs::path EditLasers(const fs::path& log, const fs::path& out,
                    const std::function<bool(std::vector<std::string>&, std::ofstream&)>& edit) {
  std::ofstream os(out);
  for (const std::string& line : Lines(log)) {
    if (!line.starts_with("FLASER ")) {
      os << line << "\n";
      continue;
    }
    std::istringstream is(line);
    std::vector<std::string> f;
    for (std::string w; is >> w;) f.push_back(w);
    if (!edit(f, os)) continue;
    for (std::size_t i = 0; i < f.size(); ++i) os << (i ? " " : "") << f[i];
    os << "\n";
  }
  return out;
}

nlohmann::json Report(const fs::path& outdir) {
  std::ifstream in(outdir / "report.json");
  return nlohmann::json::parse(in);
}

TEST(CliOptions, RunSensorPicksOneLaserAndNamesTheOthersWhenNoneMatch) {
  const fs::path dir = Fresh("sensor");
  const fs::path log = SimulatedLog(dir);
  // Each FLASER also as an RLASER 0.05 s later: two lasers, 60 scans each.
  const fs::path mixed = EditLasers(log, dir / "mixed.clf", [](auto& f, std::ofstream& os) {
    std::vector<std::string> r = f;
    r[0] = "RLASER";
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "%.6f", std::stod(f[f.size() - 3]) + 0.05);
    r[r.size() - 3] = r.back() = stamp;
    for (const std::string& w : f) os << w << " ";
    os << "\n";
    for (std::size_t i = 0; i < r.size(); ++i) os << (i ? " " : "") << r[i];
    os << "\n";
    return false;
  });
  ASSERT_EQ(RunSlam2d("run -q " + mixed.string() + " -o " + (dir / "all").string()).code, 0);
  EXPECT_EQ(slam2d::ReadTum((dir / "all" / "trajectory.tum").string()).size(), 120u);
  const RunResult r =
      RunSlam2d("run -q " + mixed.string() + " --sensor RLASER -o " + (dir / "rear").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const slam2d::Trajectory rear = slam2d::ReadTum((dir / "rear" / "trajectory.tum").string());
  const slam2d::Trajectory truth = slam2d::ReadTum((dir / "sim" / "groundtruth.tum").string());
  ASSERT_EQ(rear.size(), 60u);
  ASSERT_EQ(truth.size(), 60u);
  for (std::size_t i = 0; i < rear.size(); ++i) {
    EXPECT_NEAR(rear[i].timestamp, truth[i].timestamp + 0.05, 1e-6) << i;
  }
  const RunResult none =
      RunSlam2d("run " + log.string() + " --sensor RLASER -o " + (dir / "none").string());
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.output.find(log.string() + ": no laser record of --sensor RLASER"),
            std::string::npos)
      << none.output;
  EXPECT_NE(none.output.find("FLASER"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(dir / "none" / "trajectory.tum"));
  fs::remove_all(dir);
}

TEST(CliOptions, HelpShowsEveryCommandsDefaults) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"run", {"--resolution FLOAT:POSITIVE=0.05", "--max-range FLOAT:NONNEGATIVE=0"}},
      {"eval", {"--t-max-diff FLOAT=0.01", "--delta FLOAT=1", "--map-tolerance INT=1"}},
      {"simulate", {"--seed UINT=1", "--beams UINT=181", "--fov-deg FLOAT=180"}},
      {"map", {"--resolution FLOAT=0.05", "--png-scale INT=1"}},
      {"optimize", {"--solver TEXT=lm", "--max-iterations INT=100"}},
  };
  for (const auto& [command, options] : expected) {
    const RunResult r = RunSlam2d(command + " --help");
    EXPECT_EQ(r.code, 0) << command;
    for (const std::string& o : options) EXPECT_NE(r.output.find(o), std::string::npos) << o;
    EXPECT_NE(r.output.find("-q,--quiet"), std::string::npos) << command;
  }
}

TEST(CliOptions, SimulateTakesDashOAndStillTheOldOutWithAWarning) {
  const fs::path dir = Fresh("output");
  const std::string world = "simulate --world corridor --max-scans 20 --no-gzip ";
  const RunResult a = RunSlam2d(world + "-o " + (dir / "a").string());
  const RunResult b = RunSlam2d(world + "--output " + (dir / "b").string());
  const RunResult c = RunSlam2d(world + "--out " + (dir / "c").string());
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(b.code, 0) << b.output;
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_EQ(a.output.find("deprecated"), std::string::npos);
  EXPECT_NE(c.output.find("--out is deprecated; use -o/--output"), std::string::npos);
  EXPECT_EQ(Lines(dir / "a" / "log.clf"), Lines(dir / "b" / "log.clf"));
  EXPECT_EQ(Lines(dir / "a" / "log.clf"), Lines(dir / "c" / "log.clf"));
  EXPECT_EQ(RunSlam2d("simulate --help").output.find("--out "), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliOptions, RealTimeFactorIsNotApplicableWithoutADurationAndSkipsCorruptStamps) {
  const fs::path dir = Fresh("rtf");
  const fs::path log = SimulatedLog(dir);
  const fs::path zero = EditLasers(log, dir / "zero.clf", [](auto& f, std::ofstream&) {
    f[f.size() - 3] = f.back() = "0.000000";
    return true;
  });
  RunResult r = RunSlam2d("run " + zero.string() + " -o " + (dir / "zero_out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("real-time factor n/a"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("0x real time"), std::string::npos) << r.output;
  nlohmann::json j = Report(dir / "zero_out");
  EXPECT_TRUE(j["real_time_factor"].is_null());
  EXPECT_TRUE(j["log_duration_s"].is_null());

  // The first scan stamped 0 (an unset stamp) and scan 30's 1e9 s late: the steps from the
  // first and around scan 30 are left out; the stamps' span would give a ~1e9x factor.
  int scan = 0;
  std::vector<double> stamps;
  const fs::path corrupt = EditLasers(log, dir / "corrupt.clf", [&](auto& f, std::ofstream&) {
    stamps.push_back(std::stod(f[f.size() - 3]));
    if (scan == 0) f[f.size() - 3] = f.back() = "0.000000";
    if (scan++ == 30) f[f.size() - 3] = f.back() = std::to_string(stamps.back() + 1e9);
    return true;
  });
  r = RunSlam2d("run -q " + corrupt.string() + " -o " + (dir / "corrupt_out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: scan timestamps step backwards"), std::string::npos)
      << r.output;  // --quiet keeps warnings
  j = Report(dir / "corrupt_out");
  ASSERT_EQ(stamps.size(), 60u);
  const double expected =
      (stamps.back() - stamps[1]) - (stamps[30] - stamps[29]) - (stamps[31] - stamps[30]);
  EXPECT_NEAR(j["log_duration_s"].get<double>(), expected, 1e-6);
  EXPECT_NEAR(j["real_time_factor"].get<double>(),
              expected / j["time_s"]["total_wall"].get<double>(), 1e-6 * expected);
  EXPECT_GT(j["log_stamp_span_s"].get<double>(), 1e8);

  // Stamps out of order (scans 10 and 11 swapped, as in the Intel log): the step back is made
  // up before the steps forward count, so the duration is the stamps' span.
  scan = 0;
  const fs::path swapped = EditLasers(log, dir / "swapped.clf", [&](auto& f, std::ofstream&) {
    if (scan == 10 || scan == 11) {
      f[f.size() - 3] = f.back() = std::to_string(stamps[scan == 10 ? 11 : 10]);
    }
    ++scan;
    return true;
  });
  r = RunSlam2d("run -q " + swapped.string() + " -o " + (dir / "swapped_out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  j = Report(dir / "swapped_out");
  EXPECT_NEAR(j["log_duration_s"].get<double>(), stamps.back() - stamps.front(), 1e-6);
  fs::remove_all(dir);
}

TEST(CliOptions, QuietAndVerboseAreGlobalOnEitherSideOfTheCommand) {
  const fs::path dir = Fresh("quiet");
  const fs::path log = SimulatedLog(dir);
  const RunResult normal = RunSlam2d("run " + log.string() + " -o " + (dir / "n").string());
  ASSERT_EQ(normal.code, 0);
  EXPECT_NE(normal.output.find("slam2d run: 60 scans"), std::string::npos) << normal.output;
  for (const std::string& args : {"-q run " + log.string() + " -o " + (dir / "q1").string(),
                                  "run " + log.string() + " --quiet -o " + (dir / "q2").string()}) {
    const RunResult q = RunSlam2d(args);
    EXPECT_EQ(q.code, 0);
    EXPECT_EQ(q.output, "") << args;
    EXPECT_TRUE(fs::exists(dir / (args[0] == '-' ? "q1" : "q2") / "trajectory.tum"));
  }
  const RunResult v = RunSlam2d("run " + log.string() + " --verbose -o " + (dir / "v").string());
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("track t="), std::string::npos);
  EXPECT_EQ(normal.output.find("track t="), std::string::npos);
  const RunResult both = RunSlam2d("-q run " + log.string() + " -v -o " + (dir / "b").string());
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.output.find("excludes"), std::string::npos) << both.output;
  // eval --quiet still prints its result, without the notes.
  const RunResult e = RunSlam2d("eval --quiet " + (dir / "n").string() + " --gt " +
                                (dir / "sim" / "groundtruth.tum").string());
  EXPECT_EQ(e.code, 0);
  EXPECT_NE(e.output.find("ate vs"), std::string::npos) << e.output;
  EXPECT_EQ(e.output.find("note:"), std::string::npos) << e.output;
  fs::remove_all(dir);
}

}  // namespace
