// SPDX-License-Identifier: MIT
// The YAML config: printed defaults read back as the defaults; bad files name their line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline_config_yaml.h"
#include "shared_data.h"
#include "slam2d/core/error.h"

namespace slam2d::tools {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "slam2d_config_tests";
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigYaml, PrintedDefaultsReadBackAsTheDefaults) {
  std::ostringstream printed;
  PrintPipelineConfig(printed, DefaultPipelineConfig());
  const PipelineConfig back = ReadPipelineConfig(Write("defaults.yaml", printed.str()));
  std::ostringstream again;
  PrintPipelineConfig(again, back);
  EXPECT_EQ(printed.str(), again.str());
  EXPECT_NE(printed.str().find("loop_closure:"), std::string::npos);
}

TEST(ConfigYaml, KeysOverrideDefaults) {
  const PipelineConfig c = ReadPipelineConfig(
      Write("some.yaml", "keyframes:\n  min_translation: 0.5\nloop_closure:\n  enabled: false\n  kernel: cauchy:2\noptimizer:\n  solver: lm\n"));
  EXPECT_DOUBLE_EQ(c.keyframes.min_translation, 0.5);
  EXPECT_FALSE(c.loop_closure.enabled);
  EXPECT_EQ(c.loop_closure.kernel.type, RobustKernelType::kCauchy);
  EXPECT_DOUBLE_EQ(c.loop_closure.kernel.param, 2.0);
  EXPECT_EQ(c.optimizer.solver, Solver::kLevenbergMarquardt);
  EXPECT_DOUBLE_EQ(c.local_map.voxel_size, DefaultPipelineConfig().local_map.voxel_size);
}

TEST(ConfigYaml, InputChecksAreKeys) {
  const PipelineConfig c = ReadPipelineConfig(
      Write("input.yaml", "input:\n  max_time_gap: 30\n  min_return_fraction: 0.1\n"));
  EXPECT_DOUBLE_EQ(c.input.max_time_gap, 30.0);
  EXPECT_DOUBLE_EQ(c.input.min_return_fraction, 0.1);
}

TEST(ConfigYaml, TrackingRecoveryAreKeys) {
  const PipelineConfig c = ReadPipelineConfig(Write(
      "recovery.yaml",
      "tracking_recovery:\n  enabled: false\n  max_rmse: 0.1\n  angular_window: 0.3\n  grid_sigma: 0.2\n"));
  EXPECT_FALSE(c.tracking_recovery.enabled);
  EXPECT_DOUBLE_EQ(c.tracking_recovery.max_rmse, 0.1);
  EXPECT_DOUBLE_EQ(c.tracking_recovery.angular_window, 0.3);
  EXPECT_DOUBLE_EQ(c.tracking_recovery.grid.sigma, 0.2);
  EXPECT_DOUBLE_EQ(c.tracking_recovery.linear_window,
                   DefaultPipelineConfig().tracking_recovery.linear_window);
}

TEST(ConfigYaml, TrackingPolishIsAKeyAndNegativeTurnsItOff) {
  const PipelineConfig c = ReadPipelineConfig(
      Write("polish.yaml", "tracking_polish:\n  good_match_point_to_point_weight: -1\n"));
  EXPECT_DOUBLE_EQ(c.tracking_polish.good_match_point_to_point_weight, -1.0);
  EXPECT_THROW(ReadPipelineConfig(Write("polish_bad.yaml",
                                        "tracking_polish:\n  good_match_point_to_point_weight: -2\n")),
               ParseError);
}

TEST(ConfigYaml, ChainGateIsAKey) {
  EXPECT_TRUE(DefaultPipelineConfig().loop_closure.chain_gate);
  const PipelineConfig c =
      ReadPipelineConfig(Write("chain.yaml", "loop_closure:\n  chain_gate: false\n"));
  EXPECT_FALSE(c.loop_closure.chain_gate);
}

void ExpectError(const std::string& name, const std::string& text, std::size_t line, const std::string& needle) {
  const std::string path = Write(name, text);
  try {
    ReadPipelineConfig(path);
    FAIL() << "no error for " << name;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ConfigYaml, FactorisationAndAmbiguityAreKeys) {
  const PipelineConfig c = ReadPipelineConfig(Write(
      "factor.yaml",
      "optimizer:\n  factor: simplicial\n  reuse_factor_below_step: 0.1\n"
      "loop_closure:\n  ambiguity_distance: 0.5\n  ambiguity_ratio: 0.85\n"));
  EXPECT_EQ(c.optimizer.factor_method, FactorMethod::kSimplicial);
  EXPECT_DOUBLE_EQ(c.optimizer.reuse_factor_below_step, 0.1);
  EXPECT_DOUBLE_EQ(c.loop_closure.ambiguity_distance, 0.5);
  EXPECT_DOUBLE_EQ(c.loop_closure.ambiguity_ratio, 0.85);
  EXPECT_EQ(DefaultPipelineConfig().optimizer.factor_method, FactorMethod::kAuto);
  ExpectError("bad_factor.yaml", "optimizer:\n  factor: fast\n", 2, "is not auto, block, simplicial or supernodal");
}

TEST(ConfigYaml, BadFilesNameTheLine) {
  ExpectError("unknown_section.yaml", "keyframes:\n  min_translation: 0.5\nbogus:\n  a: 1\n", 3, "unknown section 'bogus'");
  ExpectError("unknown_key.yaml", "keyframes:\n  min_translation: 0.5\n  wrong: 1\n", 3, "unknown key 'wrong'");
  ExpectError("not_number.yaml", "keyframes:\n  min_translation: far\n", 2, "is not a number");
  ExpectError("range.yaml", "loop_closure:\n  min_inlier_ratio: 2\n", 2, "outside");
  ExpectError("integer.yaml", "local_map:\n  keyframes: 2.5\n", 2, "not an integer");
  ExpectError("kernel.yaml", "loop_closure:\n  kernel: tukey\n", 2, "loop_closure.kernel");
  ExpectError("syntax.yaml", "keyframes: [\n", 2, "YAML syntax error");
  ExpectError("complex_key.yaml", "[a]: 1\n", 1, "plain word");
}

TEST(ConfigYaml, FuzzFoundInputsAreCleanErrors) {
  const auto dir = slam2d::testing::SourcePath("tests/regression/inputs/config");
  ASSERT_TRUE(std::filesystem::exists(dir));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_THROW(ReadPipelineConfig(entry.path().string()), ParseError) << entry.path();
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace slam2d::tools
