// SPDX-License-Identifier: MIT
// The table of PipelineStats' counters and times as `slam2d run` reports them in report.json:
// for each, the object and key it is written under, the member, its unit and meaning.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <variant>

#include "slam2d/pipeline/pipeline_stats.h"

namespace slam2d {

struct StatsField {
  std::string_view group;  ///< the report.json object holding it ("" = the top level)
  std::string_view key;
  std::variant<std::size_t PipelineStats::*, double PipelineStats::*> member;
  std::string_view unit;  ///< "" = a count
  std::string_view meaning;
};

/// Every scalar member of PipelineStats. The others reach report.json derived:
/// optimization_ms as reoptimizations.median_ms, p95_ms and max_ms; first_timestamp and
/// last_timestamp as log_stamp_span_s; warnings as warnings.
std::span<const StatsField> PipelineStatsFields();

}  // namespace slam2d
