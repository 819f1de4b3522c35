// SPDX-License-Identifier: MIT
// The pipeline's YAML config file, read and written through the parameter table
// (pipeline_parameters.h).
#pragma once

#include <iosfwd>
#include <string>

#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d {

/// Reads a YAML config over the defaults (PipelineConfig{}): sections and keys as printed by
/// PrintPipelineConfig; keys left out keep their default. Throws ParseError "FILE:LINE:
/// section.key: what is wrong" on unknown sections or keys, a key given twice, wrong types or
/// values outside the parameter's bounds.
PipelineConfig ReadPipelineConfig(const std::string& path);

/// Writes `config` as YAML that ReadPipelineConfig reads back, each section and key after
/// comments giving its meaning and unit.
void PrintPipelineConfig(std::ostream& os, const PipelineConfig& config);

/// Writes the parameter reference (docs/parameters.md): every parameter with its default,
/// unit, bounds and meaning, as Markdown tables, one per section.
void PrintParameterReference(std::ostream& os);

}  // namespace slam2d
