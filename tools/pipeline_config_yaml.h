// SPDX-License-Identifier: MIT
// The pipeline's YAML config file: every parameter, its default and one line of meaning.
#pragma once

#include <iosfwd>
#include <string>

#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d::tools {

/// Reads a YAML config over the defaults: sections and keys as printed by PrintPipelineConfig;
/// keys left out keep their default. Throws ParseError (FILE:LINE) on unknown sections or
/// keys, wrong types or out-of-range values.
PipelineConfig ReadPipelineConfig(const std::string& path);

/// Writes `config` as YAML, each key with a comment giving its meaning.
void PrintPipelineConfig(std::ostream& os, const PipelineConfig& config);

}  // namespace slam2d::tools
