// SPDX-License-Identifier: MIT
// The parameter and statistics tables cover every member: a field added to an options struct
// or to PipelineStats without a table row fails here. The members are counted as the most
// initialisers the aggregate accepts (FieldCount), independently of the tables.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "slam2d/config/pipeline_parameters.h"
#include "slam2d/config/stats_fields.h"

namespace slam2d {
namespace {

/// Converts to any type: T{AnyField{}, ...} compiles with at most as many initialisers as
/// the aggregate T has members (it converts to a nested struct whole, so no brace elision).
struct AnyField {
  template <typename T>
  operator T() const;  // NOLINT: implicit on purpose; only used unevaluated
};

template <typename T, std::size_t... I>
constexpr bool InitialisableWith(std::index_sequence<I...>) {
  return requires { T{(static_cast<void>(I), AnyField{})...}; };
}

/// The number of members of the aggregate T.
template <typename T, std::size_t N = 0>
constexpr std::size_t FieldCount() {
  if constexpr (InitialisableWith<T>(std::make_index_sequence<N + 1>{})) {
    return FieldCount<T, N + 1>();
  } else {
    return N;
  }
}

struct ThreeFields {
  int a = 0;
  double b = 0.0, c = 1.0;
};
struct WithNested {
  ThreeFields inner;
  std::vector<int> v;
  RobustKernel kernel{RobustKernelType::kDcs, 1.0};
};
static_assert(FieldCount<ThreeFields>() == 3);
static_assert(FieldCount<WithNested>() == 3);  // a nested struct is one member

std::size_t Rows(std::string_view section) {
  std::size_t n = 0;
  for (const Parameter& p : PipelineParameters()) n += p.section == section;
  return n;
}

TEST(ParameterTable, EveryMemberOfEveryOptionsStructHasARow) {
  constexpr std::size_t kGrid = FieldCount<LikelihoodGridOptions>();
  // The bag's topics and frames (PipelineConfig::bag) are in the input section too.
  EXPECT_EQ(Rows("input"), FieldCount<InputChecks>() + FieldCount<BagReadOptions>());
  EXPECT_EQ(Rows("preprocess"), FieldCount<PreprocessOptions>());
  EXPECT_EQ(Rows("keyframes"), FieldCount<KeyframeOptions>());
  EXPECT_EQ(Rows("local_map"), FieldCount<LocalMapOptions>());
  EXPECT_EQ(Rows("tracking_icp"), FieldCount<IcpOptions>());
  EXPECT_EQ(Rows("loop_icp"), FieldCount<IcpOptions>());
  // The nested grid is expanded into its members.
  EXPECT_EQ(Rows("tracking_recovery"), FieldCount<TrackingRecoveryOptions>() - 1 + kGrid);
  EXPECT_EQ(Rows("tracking_polish"), FieldCount<TrackingPolishOptions>());
  EXPECT_EQ(Rows("dynamic_filter"),
            FieldCount<DynamicFilterOptions>() - 1 + FieldCount<DynamicPointOptions>());
  EXPECT_EQ(Rows("odometry_noise"), FieldCount<OdometryNoise>());
  EXPECT_EQ(Rows("match_noise"), FieldCount<MatchNoiseFloor>());
  // The robust kernel is one value ("dcs:10"); the grid and the free-space check's options
  // are expanded.
  EXPECT_EQ(Rows("loop_closure"),
            FieldCount<LoopClosureOptions>() - 2 + kGrid + FieldCount<DynamicPointOptions>());
  // The optimiser's kernels (one row per edge kind) and PCG options are expanded; its callback
  // is not a parameter; final_iterations (a PipelineConfig member) is in this section.
  const std::size_t kernels = std::tuple_size_v<KernelSet>;
  EXPECT_EQ(Rows("optimizer"),
            FieldCount<OptimizerOptions>() - 3 + kernels + FieldCount<PcgOptions>() + 1);
  // The localiser's ICP has a section of its own; its grid is expanded.
  EXPECT_EQ(Rows("localization"), FieldCount<LocalizerOptions>() - 2 + kGrid);
  EXPECT_EQ(Rows("localization_icp"), FieldCount<IcpOptions>());
  // One section per PipelineConfig member, but final_iterations and bag, and two for
  // localization.
  EXPECT_EQ(PipelineParameterSections().size() + 2 - 1, FieldCount<PipelineConfig>());
}

TEST(ParameterTable, NamesAreUniqueAndSectionsContiguousInTheirOrder) {
  std::set<std::string> names;
  std::size_t section = 0;
  const auto sections = PipelineParameterSections();
  for (const Parameter& p : PipelineParameters()) {
    EXPECT_TRUE(names.insert(p.name()).second) << p.name() << " twice";
    while (section < sections.size() && sections[section].name != p.section) ++section;
    ASSERT_LT(section, sections.size()) << p.name() << " out of section order";
    EXPECT_FALSE(p.meaning.empty()) << p.name();
  }
  for (const ParameterSection& s : sections) EXPECT_GT(Rows(s.name), 0u) << s.name;
}

TEST(ParameterTable, TheLocalisersIcpIsTrackingsWithANarrowerGateAndFewerIterations) {
  PipelineConfig c;
  std::map<std::string_view, std::string> tracking, localization;
  for (const Parameter& p : PipelineParameters()) {
    if (p.section == "tracking_icp") tracking[p.key] = FormatParameter(p.field(c));
    if (p.section == "localization_icp") localization[p.key] = FormatParameter(p.field(c));
  }
  ASSERT_EQ(tracking.size(), localization.size());
  for (const auto& [key, value] : tracking) {
    if (key == "max_iterations" || key == "max_correspondence_distance" ||
        key == "point_to_line_iterations") {
      continue;
    }
    EXPECT_EQ(localization[key], value) << key;
  }
  EXPECT_EQ(c.localization.icp.max_iterations, 15);
  EXPECT_DOUBLE_EQ(c.localization.icp.max_correspondence_distance, 0.3);
  EXPECT_EQ(c.localization.icp.point_to_line_iterations, 5);
}

TEST(ParameterTable, DefaultsLieWithinFiniteBounds) {
  PipelineConfig defaults;
  for (const Parameter& p : PipelineParameters()) {
    const ParameterRef ref = p.field(defaults);
    double value = 0.0;
    if (const auto* d = std::get_if<double*>(&ref)) {
      value = **d;
    } else if (const auto* i = std::get_if<int*>(&ref)) {
      value = **i;
    } else if (const auto* z = std::get_if<std::size_t*>(&ref)) {
      value = static_cast<double>(**z);
    } else {
      continue;
    }
    EXPECT_TRUE(std::isfinite(p.min) && std::isfinite(p.max) && p.min < p.max) << p.name();
    EXPECT_GE(value, p.min) << p.name();
    EXPECT_LE(value, p.max) << p.name();
  }
}

TEST(ParameterTable, PipelineConfigIsTheTunedPipeline) {
  // The values the pipeline was tuned with, where they differ from the components' own.
  const PipelineConfig c;
  EXPECT_EQ(c.optimizer.solver, Solver::kGaussNewton);
  EXPECT_EQ(c.optimizer.max_iterations, 6);
  EXPECT_DOUBLE_EQ(c.optimizer.relative_chi2_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(c.optimizer.step_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(c.tracking_icp.max_correspondence_distance, 0.5);
  EXPECT_DOUBLE_EQ(c.tracking_icp.degeneracy_ratio, 50.0);
  EXPECT_EQ(c.tracking_icp.point_to_line_iterations, 10);
  EXPECT_DOUBLE_EQ(c.tracking_icp.point_to_point_weight, 0.3);
  EXPECT_EQ(c.loop_icp.max_iterations, 40);
  EXPECT_DOUBLE_EQ(c.loop_icp.max_correspondence_distance, 0.6);
  EXPECT_DOUBLE_EQ(c.loop_icp.degeneracy_ratio, 25.0);
  EXPECT_EQ(c.loop_icp.point_to_line_iterations, 10);
  EXPECT_EQ(c.tracking_recovery.grid.levels, 4);
  EXPECT_EQ(c.loop_closure.kernel.type, RobustKernelType::kDcs);
  EXPECT_DOUBLE_EQ(c.loop_closure.kernel.param, 10.0);
  EXPECT_EQ(c.final_iterations, 30);
  // Everything else is the components' default.
  EXPECT_EQ(c.tracking_icp.max_iterations, IcpOptions{}.max_iterations);
  EXPECT_EQ(c.loop_icp.min_points, IcpOptions{}.min_points);
  EXPECT_EQ(c.optimizer.factor_method, OptimizerOptions{}.factor_method);
  // DefaultPipelineConfig() is the same.
  PipelineConfig a, b = DefaultPipelineConfig();
  for (const Parameter& p : PipelineParameters()) {
    EXPECT_EQ(FormatParameter(p.field(a)), FormatParameter(p.field(b))) << p.name();
  }
}

TEST(StatsTable, EveryScalarMemberOfPipelineStatsHasARow) {
  // optimization_ms, loop_search_radii, loop_linear_windows, first_timestamp, last_timestamp
  // and warnings reach report.json derived.
  EXPECT_EQ(PipelineStatsFields().size() + 6, FieldCount<PipelineStats>());
}

TEST(StatsTable, RowsReadDistinctMembersUnderDistinctKeys) {
  PipelineStats stats;
  const auto fields = PipelineStatsFields();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::visit([&](auto member) { stats.*member = static_cast<double>(i + 1); }, fields[i].member);
  }
  std::set<std::pair<std::string_view, std::string_view>> keys;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    double value = 0.0;
    std::visit([&](auto member) { value = static_cast<double>(stats.*member); }, fields[i].member);
    EXPECT_EQ(value, static_cast<double>(i + 1)) << fields[i].key << " shares its member";
    EXPECT_TRUE(keys.insert({fields[i].group, fields[i].key}).second) << fields[i].key;
    EXPECT_FALSE(fields[i].meaning.empty()) << fields[i].key;
  }
}

}  // namespace
}  // namespace slam2d
