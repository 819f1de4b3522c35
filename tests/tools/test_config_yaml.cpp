// SPDX-License-Identifier: MIT
// The YAML config through the parameter table: every parameter round-trips, bounds and types
// are enforced, bad files name their line and key, docs/parameters.md is up to date.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <type_traits>

#include "shared_data.h"
#include "slam2d/config/enum_names.h"
#include "slam2d/config/pipeline_config_yaml.h"
#include "slam2d/config/pipeline_parameters.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  // One folder per test: ctest runs the tests in parallel, and several write "bad.yaml".
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto dir = std::filesystem::temp_directory_path() / ("slam2d_config_tests_" + test);
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string Yaml(const Parameter& p, const std::string& value) {
  return std::string(p.section) + ":\n  " + std::string(p.key) + ": " + value + "\n";
}

/// Every parameter's value, as printed.
std::vector<std::string> Values(PipelineConfig c) {
  std::vector<std::string> values;
  for (const Parameter& p : PipelineParameters()) values.push_back(FormatParameter(p.field(c)));
  return values;
}

/// A value of `p` other than its default, within its bounds, as YAML text.
std::string OtherValue(const Parameter& p) {
  PipelineConfig defaults;
  return std::visit(
      [&](auto* d) -> std::string {
        using T = std::remove_pointer_t<decltype(d)>;
        std::ostringstream os;
        os << std::setprecision(17);
        if constexpr (std::is_same_v<T, bool>) {
          os << (*d ? "false" : "true");
        } else if constexpr (std::is_same_v<T, double>) {
          os << (*d < p.max ? 0.5 * (*d + p.max) : 0.5 * (*d + p.min));
        } else if constexpr (std::is_integral_v<T>) {
          os << (static_cast<double>(*d) < p.max ? *d + 1 : *d - 1);
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          os << (d->type == RobustKernelType::kCauchy ? "huber:0.5" : "cauchy:2.5");
        } else if constexpr (std::is_same_v<T, FactorMethod>) {
          os << (*d == FactorMethod::kSimplicial ? "block" : "simplicial");
        } else if constexpr (std::is_same_v<T, FillOrdering>) {
          os << (*d == FillOrdering::kNestedDissection ? "amd" : "metis");
        } else if constexpr (std::is_same_v<T, std::string>) {
          os << (d->empty() ? "\"/other \\\"name\\\"\"" : "\"\"");
        } else {
          for (const auto& n : EnumNames(T{})) {
            if (n.value != *d) return std::string(n.name);
          }
        }
        return os.str();
      },
      p.field(defaults));
}

TEST(ConfigYaml, PrintedDefaultsReadBackAsTheDefaults) {
  std::ostringstream printed;
  PrintPipelineConfig(printed, PipelineConfig{});
  const PipelineConfig back = ReadPipelineConfig(Write("defaults.yaml", printed.str()));
  EXPECT_EQ(Values(back), Values(PipelineConfig{}));
  for (const Parameter& p : PipelineParameters()) {
    EXPECT_NE(printed.str().find("\n  " + std::string(p.key) + ": "), std::string::npos)
        << p.name();
  }
}

TEST(ConfigYaml, EveryParameterRoundTripsAndSetsOnlyItsMember) {
  const std::vector<std::string> defaults = Values(PipelineConfig{});
  const auto rows = PipelineParameters();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string text = OtherValue(rows[i]);
    const PipelineConfig c = ReadPipelineConfig(Write("one.yaml", Yaml(rows[i], text)));
    const std::vector<std::string> values = Values(c);
    for (std::size_t j = 0; j < rows.size(); ++j) {
      if (j == i) {
        EXPECT_NE(values[j], defaults[j]) << rows[i].name() << ": " << text;
      } else {
        EXPECT_EQ(values[j], defaults[j]) << rows[i].name() << " also set " << rows[j].name();
      }
    }
  }
}

TEST(ConfigYaml, AConfigWithEveryValueChangedPrintsAndReadsBackTheSame) {
  std::string grouped;
  for (const ParameterSection& s : PipelineParameterSections()) {
    grouped += std::string(s.name) + ":\n";
    for (const Parameter& p : PipelineParameters()) {
      if (p.section == s.name) grouped += "  " + std::string(p.key) + ": " + OtherValue(p) + "\n";
    }
  }
  const PipelineConfig changed = ReadPipelineConfig(Write("all.yaml", grouped));
  const std::vector<std::string> defaults = Values(PipelineConfig{});
  const std::vector<std::string> values = Values(changed);
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_NE(values[i], defaults[i]) << PipelineParameters()[i].name();
  }
  std::ostringstream printed;
  PrintPipelineConfig(printed, changed);
  EXPECT_EQ(Values(ReadPipelineConfig(Write("all_printed.yaml", printed.str()))), values);
}

TEST(ConfigYaml, KeysSetTheMembersTheyName) {
  const PipelineConfig c = ReadPipelineConfig(
      Write("some.yaml",
            "keyframes:\n  min_translation: 0.5\n"
            "tracking_icp:\n  gate_rmse_factor: 5\n  kernel: cauchy\n  normal_neighbors: 8\n"
            "tracking_recovery:\n  grid_sigma: 0.2\n  grid_levels: 3\n"
            "dynamic_filter:\n  margin: 0.4\n"
            "loop_icp:\n  min_points: 20\n"
            "loop_closure:\n  enabled: false\n  kernel: cauchy:2\n  grid_max_extent: 300\n"
            "optimizer:\n  solver: lm\n  factor: simplicial\n  pcg_max_iterations: 7\n"
            "  loop_closure_kernel: huber:3\n  final_iterations: 12\n"
            "preprocess:\n  voxel_filter: none\n"
            "input:\n  scan_topic: /base_scan\n  base_frame: 'base_footprint'\n"));
  const PipelineConfig d;
  EXPECT_EQ(c.bag.scan_topic, "/base_scan");
  EXPECT_EQ(c.bag.base_frame, "base_footprint");
  EXPECT_EQ(c.bag.odom_topic, "");
  EXPECT_DOUBLE_EQ(c.keyframes.min_translation, 0.5);
  EXPECT_DOUBLE_EQ(c.tracking_icp.gate_rmse_factor, 5.0);
  EXPECT_EQ(c.tracking_icp.kernel, IcpKernel::kCauchy);
  EXPECT_EQ(c.tracking_icp.normal_neighbors, 8u);
  EXPECT_EQ(c.loop_icp.kernel, IcpKernel::kHuber);
  EXPECT_DOUBLE_EQ(c.tracking_recovery.grid.sigma, 0.2);
  EXPECT_EQ(c.tracking_recovery.grid.levels, 3);
  EXPECT_EQ(c.loop_closure.grid.levels, d.loop_closure.grid.levels);
  EXPECT_DOUBLE_EQ(c.dynamic_filter.points.margin, 0.4);
  EXPECT_EQ(c.loop_icp.min_points, 20u);
  EXPECT_EQ(c.tracking_icp.min_points, d.tracking_icp.min_points);
  EXPECT_FALSE(c.loop_closure.enabled);
  EXPECT_EQ(c.loop_closure.kernel.type, RobustKernelType::kCauchy);
  EXPECT_DOUBLE_EQ(c.loop_closure.kernel.param, 2.0);
  EXPECT_DOUBLE_EQ(c.loop_closure.grid.max_extent, 300.0);
  EXPECT_EQ(c.optimizer.solver, Solver::kLevenbergMarquardt);
  EXPECT_EQ(c.optimizer.factor_method, FactorMethod::kSimplicial);
  EXPECT_EQ(c.optimizer.pcg.max_iterations, 7);
  const RobustKernel& loops = c.optimizer.kernels[static_cast<std::size_t>(EdgeKind::kLoopClosure)];
  EXPECT_EQ(loops.type, RobustKernelType::kHuber);
  EXPECT_DOUBLE_EQ(loops.param, 3.0);
  EXPECT_EQ(c.optimizer.kernels[static_cast<std::size_t>(EdgeKind::kOdometry)].type,
            RobustKernelType::kNone);
  EXPECT_EQ(c.final_iterations, 12);
  EXPECT_EQ(c.preprocess.voxel_filter, VoxelFilter::kNone);
  EXPECT_DOUBLE_EQ(c.local_map.voxel_size, d.local_map.voxel_size);
}

void ExpectError(const std::string& text, std::size_t line, const std::string& needle) {
  const std::string path = Write("bad.yaml", text);
  try {
    ReadPipelineConfig(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line) + ": "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ConfigYaml, BoundsAreEnforcedAndInclusive) {
  for (const Parameter& p : PipelineParameters()) {
    PipelineConfig probe;
    const ParameterRef ref = p.field(probe);
    const bool integer =
        std::holds_alternative<int*>(ref) || std::holds_alternative<std::size_t*>(ref);
    if (!integer && !std::holds_alternative<double*>(ref)) continue;
    std::ostringstream min, max, below, above;
    min << std::setprecision(17) << p.min;
    max << std::setprecision(17) << p.max;
    const double step = integer ? 1.0 : std::max(1e-3 * std::abs(p.min), 1e-9);
    below << std::setprecision(17) << p.min - step;
    above << std::setprecision(17) << p.max + (integer ? 1.0 : 1e-3 * std::abs(p.max));
    EXPECT_NO_THROW(ReadPipelineConfig(Write("min.yaml", Yaml(p, min.str())))) << p.name();
    EXPECT_NO_THROW(ReadPipelineConfig(Write("max.yaml", Yaml(p, max.str())))) << p.name();
    ExpectError(Yaml(p, below.str()), 2, p.name() + ": " + below.str() + " outside [");
    ExpectError(Yaml(p, above.str()), 2, p.name() + ": " + above.str() + " outside [");
    ExpectError(Yaml(p, "far"), 2, p.name() + ": 'far' is not a number");
    if (integer) ExpectError(Yaml(p, std::to_string(p.min + 0.5)), 2, "is not an integer");
  }
}

TEST(ConfigYaml, ChoicesAreEnforced) {
  ExpectError("optimizer:\n  factor: fast\n", 2,
              "optimizer.factor: 'fast' is not auto, block, simplicial or supernodal");
  ExpectError("optimizer:\n  solver: newton\n", 2, "optimizer.solver: 'newton' is not gn or lm");
  ExpectError("loop_icp:\n  kernel: tukey\n", 2,
              "loop_icp.kernel: 'tukey' is not none, huber or cauchy");
  ExpectError("preprocess:\n  voxel_filter: octree\n", 2, "'octree' is not none or grid");
  ExpectError("loop_closure:\n  kernel: tukey\n", 2, "loop_closure.kernel: unknown robust kernel");
  ExpectError("loop_closure:\n  enabled: maybe\n", 2,
              "loop_closure.enabled: 'maybe' is not true or false");
}

TEST(ConfigYaml, BadFilesNameTheLineAndTheKey) {
  ExpectError("keyframes:\n  min_translation: 0.5\nbogus:\n  a: 1\n", 3, "bogus: unknown section");
  ExpectError("loop_closur:\n  enabled: false\n", 1, "did you mean 'loop_closure'?");
  ExpectError("keyframes:\n  min_translation: 0.5\n  wrong: 1\n", 3,
              "keyframes.wrong: unknown key");
  ExpectError("loop_closure:\n  max_radiu: 3\n", 2,
              "loop_closure.max_radiu: unknown key (did you mean 'max_radius'?)");
  ExpectError("keyframes:\n  min_rotation: 0.1\n  min_rotation: 0.2\n", 3,
              "keyframes.min_rotation: given twice (first on line 2)");
  ExpectError("keyframes:\n  min_rotation: 0.1\nkeyframes:\n  min_translation: 1\n", 3,
              "keyframes: section given twice (first on line 1)");
  ExpectError("keyframes:\n  min_rotation: [1, 2]\n", 2,
              "keyframes.min_rotation: expected a single value");
  ExpectError("keyframes: 3\n", 1, "keyframes: section must be a map of keys");
  ExpectError("keyframes: [\n", 2, "YAML syntax error");
  ExpectError("[a]: 1\n", 1, "plain word");
  ExpectError("- a\n", 1, "config must be a map of sections");
}

TEST(ConfigYaml, EmptyFilesAndSectionsKeepTheDefaults) {
  EXPECT_EQ(Values(ReadPipelineConfig(Write("empty.yaml", ""))), Values(PipelineConfig{}));
  EXPECT_EQ(Values(ReadPipelineConfig(Write("empty_section.yaml", "loop_closure:\n"))),
            Values(PipelineConfig{}));
  EXPECT_THROW(ReadPipelineConfig("/nonexistent/slam2d.yaml"), ParseError);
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

TEST(ConfigYaml, TheCommittedParameterReferenceIsUpToDate) {
  std::ostringstream generated;
  PrintParameterReference(generated);
  std::ifstream in(slam2d::testing::SourcePath("docs/parameters.md"));
  ASSERT_TRUE(in.good()) << "docs/parameters.md is missing";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), generated.str())
      << "docs/parameters.md is out of date: regenerate it with\n"
         "  build/tools/slam2d run --print-config --markdown > docs/parameters.md";
  for (const Parameter& p : PipelineParameters()) {
    EXPECT_NE(generated.str().find("| `" + std::string(p.key) + "` |"), std::string::npos)
        << p.name();
  }
}

}  // namespace
}  // namespace slam2d
