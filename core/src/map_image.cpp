// SPDX-License-Identifier: MIT
// Writing ROS map_server / nav2 map files: a binary PGM and a YAML of a few keys (they are
// read back in map_yaml_reader.cpp).
#include "slam2d/core/map_image.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

constexpr unsigned char kPgmOccupied = 0;
constexpr unsigned char kPgmFree = 254;
constexpr unsigned char kPgmUnknown = 205;

/// 12 significant digits when that reads back within 1e-12 relative (hides the binary noise
/// of origin = cells * resolution, e.g. -19.950000000000003), else the shortest exact text.
std::string FormatDouble(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 12);
  double back = 0.0;
  std::from_chars(buf, res.ptr, back);
  if (std::abs(back - v) > 1e-12 * std::max(1.0, std::abs(v))) {
    res = std::to_chars(buf, buf + sizeof(buf), v);
  }
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

MapRows RowsOf(const MapImage& map) {
  if (map.width <= 0 || map.height <= 0 ||
      map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw Error("map size " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                " does not match its " + std::to_string(map.cells.size()) + " cells");
  }
  MapRows rows;
  rows.resolution = map.resolution;
  rows.origin = map.origin;
  rows.width = map.width;
  rows.height = map.height;
  rows.fill = [&map](int row, std::int8_t* out) {
    std::copy_n(map.cells.data() + static_cast<std::size_t>(row) * map.width, map.width, out);
  };
  return rows;
}

void WriteMapPgmYaml(const std::string& prefix, const MapImage& map,
                     const MapYamlOptions& options) {
  MapRows rows;
  try {
    rows = RowsOf(map);
  } catch (const Error& e) {
    throw Error(std::string("WriteMapPgmYaml: ") + e.what());
  }
  WriteMapPgmYaml(prefix, rows, options);
}

void WriteMapPgmYaml(const std::string& prefix, const MapRows& map,
                     const MapYamlOptions& options) {
  if (map.width <= 0 || map.height <= 0 || !map.fill) {
    throw Error("WriteMapPgmYaml: map size " + std::to_string(map.width) + " x " +
                std::to_string(map.height) + " has no cells");
  }
  if (!(map.resolution > 0.0) || !std::isfinite(map.resolution)) {
    throw Error("WriteMapPgmYaml: resolution must be positive");
  }
  if (!(options.free_thresh >= 0.0 && options.free_thresh < options.occupied_thresh &&
        options.occupied_thresh <= 1.0)) {
    throw Error("WriteMapPgmYaml: need 0 <= free_thresh < occupied_thresh <= 1");
  }
  // Same classification as nav2's map_saver: value <= free -> free, >= occupied -> occupied.
  const int free_int = static_cast<int>(std::lround(options.free_thresh * 100.0));
  const int occ_int = static_cast<int>(std::lround(options.occupied_thresh * 100.0));
  const std::filesystem::path pgm_path = prefix + ".pgm";
  WriteFileAtomically(pgm_path.string(), [&](std::ostream& os) {
    os << "P5\n# slam2d occupancy map, resolution " << FormatDouble(map.resolution)
       << " m/cell\n" << map.width << " " << map.height << "\n255\n";
    std::vector<std::int8_t> cells(static_cast<std::size_t>(map.width));
    std::string line(static_cast<std::size_t>(map.width), '\0');
    // PGM rows run top (largest y) to bottom.
    for (int row = map.height - 1; row >= 0; --row) {
      map.fill(row, cells.data());
      for (int col = 0; col < map.width; ++col) {
        const int v = cells[col];
        unsigned char px = kPgmUnknown;
        if (v >= 0 && v <= 100) {
          if (v <= free_int) {
            px = kPgmFree;
          } else if (v >= occ_int) {
            px = kPgmOccupied;
          }
        }
        line[col] = static_cast<char>(px);
      }
      os.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  });
  WriteFileAtomically(prefix + ".yaml", [&](std::ostream& os) {
    os << "image: " << pgm_path.filename().string() << "\n"
       << "mode: trinary\n"
       << "resolution: " << FormatDouble(map.resolution) << "\n"
       << "origin: [" << FormatDouble(map.origin.x()) << ", " << FormatDouble(map.origin.y())
       << ", 0.0]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << FormatDouble(options.occupied_thresh) << "\n"
       << "free_thresh: " << FormatDouble(options.free_thresh) << "\n";
  });
}

}  // namespace slam2d
