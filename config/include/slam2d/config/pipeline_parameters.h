// SPDX-License-Identifier: MIT
// The table of the pipeline's parameters: for each, its name in the config file, the member of
// PipelineConfig it sets, its unit, bounds and meaning. The YAML reader, `slam2d run
// --print-config` and docs/parameters.md are all driven by it; the defaults are the
// PipelineConfig{} members'.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d {

/// The member a parameter sets, by type.
using ParameterRef = std::variant<double*, int*, std::size_t*, bool*, Solver*, IcpKernel*,
                                  VoxelFilter*, FactorMethod*, FillOrdering*, RobustKernel*,
                                  MotionPrior*, std::string*>;

struct Parameter {
  std::string_view section;                ///< YAML section, e.g. "loop_closure"
  std::string_view key;                    ///< key in it, e.g. "max_radius"
  ParameterRef (*field)(PipelineConfig&);  ///< the member of a config it sets
  std::string_view unit;                   ///< "m", "rad", "s", ... ("" = none)
  std::string_view meaning;
  double min = 0.0;  ///< inclusive bounds of a number (unused for the other types)
  double max = 0.0;

  std::string name() const;  ///< "section.key"
};

/// A section of the config file and what its parameters are about.
struct ParameterSection {
  std::string_view name;
  std::string_view meaning;
};

/// Every parameter, section by section in the order of PipelineConfig's members.
std::span<const Parameter> PipelineParameters();
/// The sections, in the same order.
std::span<const ParameterSection> PipelineParameterSections();

/// The value as the config file spells it (numbers in their shortest exact form).
std::string FormatParameter(const ParameterRef& ref);
/// What a value may be: "[0, 1000]", "true or false", "gn or lm", ...
std::string ParameterRange(const Parameter& parameter);

}  // namespace slam2d
