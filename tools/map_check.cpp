// SPDX-License-Identifier: MIT
#include "map_check.h"

#include <cstdio>

#include "slam2d/core/map_png.h"

namespace slam2d::tools {
namespace {

nlohmann::json Point(const Eigen::Vector2d& p) { return {{"x", p.x()}, {"y", p.y()}}; }

nlohmann::json Keyframes(const std::vector<std::size_t>& ids, const std::vector<double>& stamps) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k : ids) {
    out.push_back({{"node", k}, {"stamp", k < stamps.size() ? stamps[k] : 0.0}});
  }
  return out;
}

}  // namespace

nlohmann::json MapConsistencyJson(const MapConsistency& check, const std::vector<double>& stamps) {
  nlohmann::json regions = nlohmann::json::array();
  for (const InconsistentRegion& r : check.regions) {
    regions.push_back({{"centre", Point(r.centre)},
                       {"min", Point(r.min)},
                       {"max", Point(r.max)},
                       {"length_m", r.length},
                       {"width_m", r.width},
                       {"beams", r.beams},
                       {"traversals", r.traversals},
                       {"keyframes", Keyframes(r.keyframes, stamps)},
                       {"seen_through_by", Keyframes(r.viewers, stamps)}});
  }
  return {{"score", check.score},
          {"consistent", check.regions.empty()},
          {"endpoints_tested", check.tested},
          {"endpoints_contradicted", check.contradicted},
          {"regions", regions}};
}

std::vector<std::string> MapConsistencyWarnings(const MapConsistency& check) {
  std::vector<std::string> out;
  for (const InconsistentRegion& r : check.regions) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the map contradicts itself near (%.1f, %.1f): a loop closure was probably "
                  "missed (a %.1f m structure hit by %zu keyframes, seen through by %zu others)",
                  r.centre.x(), r.centre.y(), r.length, r.keyframes.size(), r.viewers.size());
    out.emplace_back(buf);
  }
  return out;
}

void WriteMapConsistencyPng(const std::string& path, const MapImage& map,
                            const MapConsistency& check) {
  MapPngOptions options;
  options.scale = map.width * map.height < 1000 * 1000 ? 2 : 1;
  RgbImage canvas = DrawMap(map, options);
  const int s = options.scale;
  const Rgb kLoose{255, 150, 0}, kRegion{230, 0, 0};
  for (const ContradictedPoint& c : check.points) {
    const Eigen::Vector2d p = MapPixel(map, s, c.p);
    canvas.DrawLine(p.x(), p.y(), p.x(), p.y(), c.region < 0 ? kLoose : kRegion, s + 1);
  }
  for (const InconsistentRegion& r : check.regions) {
    const Eigen::Vector2d a = MapPixel(map, s, r.min - Eigen::Vector2d(0.2, 0.2));
    const Eigen::Vector2d b = MapPixel(map, s, r.max + Eigen::Vector2d(0.2, 0.2));
    canvas.DrawLine(a.x(), a.y(), b.x(), a.y(), kRegion, 2);
    canvas.DrawLine(b.x(), a.y(), b.x(), b.y(), kRegion, 2);
    canvas.DrawLine(b.x(), b.y(), a.x(), b.y(), kRegion, 2);
    canvas.DrawLine(a.x(), b.y(), a.x(), a.y(), kRegion, 2);
  }
  WritePng(path, canvas);
}

}  // namespace slam2d::tools
