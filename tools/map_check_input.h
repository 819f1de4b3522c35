// SPDX-License-Identifier: MIT
// The arguments of `slam2d eval --map-check` (map_check.h runs it).
#pragma once

#include <string>

namespace slam2d::tools {

/// What `slam2d eval --map-check OUTDIR` reads besides OUTDIR/keyframes.tum (and map.yaml for
/// the picture): the run's log and config, by default those report.json names.
struct MapCheckInput {
  std::string outdir;  ///< a `slam2d run` output directory
  std::string log;     ///< "" = report.json's "input"
  std::string config;  ///< "" = report.json's "config" ("defaults": none)
  std::string png;     ///< "" = no picture
};

}  // namespace slam2d::tools
