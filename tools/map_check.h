// SPDX-License-Identifier: MIT
// What `slam2d run` and `slam2d eval --map-check` say of the map's check of itself
// (slam2d/pipeline/map_consistency.h): report.json's map_consistency, the warnings, and
// map_consistency.png.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "map_check_input.h"
#include "slam2d/core/map_image.h"
#include "slam2d/pipeline/map_consistency.h"

namespace slam2d::tools {

/// `map_consistency` of report.json: the score, the counts, and each region with its centre,
/// bounding box, length, width, beams and the keyframes involved (node index and stamp of
/// each keyframe hitting it and seeing through it; `stamps` by node index).
nlohmann::json MapConsistencyJson(const MapConsistency& check, const std::vector<double>& stamps);

/// One warning per region: "the map contradicts itself near (x, y): a loop closure was
/// probably missed ...".
std::vector<std::string> MapConsistencyWarnings(const MapConsistency& check);

/// The map with every contradicted endpoint drawn over it (orange; red within a region) and
/// each region's bounding box (red), written to `path` atomically, a row at a time.
void WriteMapConsistencyPng(const std::string& path, const MapRows& map,
                            const MapConsistency& check);

/// Runs the check on an existing run: the keyframes of OUTDIR/keyframes.tum (poses and
/// stamps), each with the log's scan of the same stamp, under the config's map_consistency
/// options. Sets doc["map_consistency"] as report.json has it, plus the files it read, and adds
/// a summary to `table`; prints a warning per region on stderr. Throws slam2d::Error naming the
/// file when a keyframe has no scan in the log, or the log or config cannot be found.
void CheckRunMap(const MapCheckInput& input, nlohmann::json& doc, std::ostream& table);

/// `slam2d eval`'s --map-check OUTDIR, --map-check-log, --map-check-config, --map-check-png.
void AddMapCheckOptions(CLI::App& cmd, MapCheckInput& input);

}  // namespace slam2d::tools
