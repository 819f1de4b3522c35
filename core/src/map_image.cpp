// SPDX-License-Identifier: MIT
// ROS map_server / nav2 map files: a binary PGM and a YAML of a few keys.
#include "slam2d/core/map_image.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"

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

std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string Unquote(std::string_view s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
    return std::string(s.substr(1, s.size() - 2));
  }
  return std::string(s);
}

double ParseYamlNumber(std::string_view text, const std::string& file, std::size_t line,
                       const char* what) {
  text = Trim(text);
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() ||
      !std::isfinite(v)) {
    throw ParseError(file, line, std::string("bad ") + what + " '" + std::string(text) + "'");
  }
  return v;
}

struct YamlValue {
  std::string text;
  std::size_t line = 0;
};

/// The few top-level `key: value` pairs of a map YAML ('#' comments, quoted strings,
/// flow sequences kept as text). Not a general YAML parser: nested blocks are rejected.
std::map<std::string, YamlValue> ReadFlatYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot open map YAML");
  std::map<std::string, YamlValue> values;
  std::string raw;
  std::size_t line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line = raw;
    // A '#' starts a comment unless it is inside quotes.
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#') {
        line = line.substr(0, i);
        break;
      }
    }
    if (Trim(line).empty() || Trim(line) == "---") continue;
    if (line.front() == ' ' || line.front() == '\t') {
      throw ParseError(path, line_no, "unexpected indented line (nested YAML is not supported)");
    }
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) throw ParseError(path, line_no, "expected 'key: value'");
    const std::string key(Trim(line.substr(0, colon)));
    const std::string value = Unquote(Trim(line.substr(colon + 1)));
    if (key.empty()) throw ParseError(path, line_no, "empty key");
    if (values.count(key) != 0) throw ParseError(path, line_no, "duplicate key '" + key + "'");
    values[key] = {value, line_no};
  }
  if (in.bad()) throw ParseError(path, line_no, "read error");
  return values;
}

/// 8-bit grey image, top row first.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;
};

/// Reads a PGM (P5 8/16-bit or P2), scaling 16-bit values to 0..255.
GrayImage ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open map image");
  std::string magic;
  in >> magic;
  if (magic != "P5" && magic != "P2") throw ParseError(path, 1, "not a PGM (magic '" + magic + "')");
  auto next_int = [&](const char* what) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    long long v = -1;
    if (!(in >> v) || v <= 0) throw ParseError(path, 0, std::string("bad PGM header ") + what);
    return v;
  };
  const long long w = next_int("width");
  const long long h = next_int("height");
  const long long maxval = next_int("maxval");
  if (maxval > 65535) throw ParseError(path, 0, "bad PGM maxval " + std::to_string(maxval));
  if (w > 1'000'000 || h > 1'000'000 || w * h > (1LL << 32)) {
    throw ParseError(path, 0, "PGM too large: " + std::to_string(w) + " x " + std::to_string(h));
  }
  GrayImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  const std::size_t n = static_cast<std::size_t>(w * h);
  img.pixels.resize(n);
  auto scale = [&](long long v) {
    if (v > maxval) throw ParseError(path, 0, "PGM value above maxval");
    return static_cast<unsigned char>(std::lround(static_cast<double>(v) * 255.0 / maxval));
  };
  if (magic == "P5") {
    in.get();  // the single whitespace after maxval
    const std::size_t bpp = maxval > 255 ? 2 : 1;
    std::vector<unsigned char> raw(n * bpp);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    if (static_cast<std::size_t>(in.gcount()) != raw.size()) {
      throw ParseError(path, 0, "PGM truncated: expected " + std::to_string(raw.size()) +
                                    " pixel bytes, got " + std::to_string(in.gcount()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const long long v = bpp == 1 ? raw[i] : (raw[2 * i] << 8) | raw[2 * i + 1];
      img.pixels[i] = maxval == 255 ? static_cast<unsigned char>(v) : scale(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      long long v = 0;
      if (!(in >> v) || v < 0) throw ParseError(path, 0, "PGM truncated or bad pixel value");
      img.pixels[i] = scale(v);
    }
  }
  return img;
}

}  // namespace

void WriteMapPgmYaml(const std::string& prefix, const MapImage& map, const MapYamlOptions& options) {
  if (map.width <= 0 || map.height <= 0 ||
      map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw Error("WriteMapPgmYaml: map size " + std::to_string(map.width) + " x " +
                std::to_string(map.height) + " does not match its " +
                std::to_string(map.cells.size()) + " cells");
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
  std::string pgm = "P5\n# slam2d occupancy map, resolution " + FormatDouble(map.resolution) +
                    " m/cell\n" + std::to_string(map.width) + " " + std::to_string(map.height) +
                    "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + map.cells.size());
  for (int row = 0; row < map.height; ++row) {
    // PGM rows run top (largest y) to bottom.
    char* out = pgm.data() + header + static_cast<std::size_t>(map.height - 1 - row) * map.width;
    for (int col = 0; col < map.width; ++col) {
      const int v = map.at(col, row);
      unsigned char px = kPgmUnknown;
      if (v >= 0 && v <= 100) {
        if (v <= free_int) {
          px = kPgmFree;
        } else if (v >= occ_int) {
          px = kPgmOccupied;
        }
      }
      out[col] = static_cast<char>(px);
    }
  }
  const std::filesystem::path pgm_path = prefix + ".pgm";
  WriteBytesAtomically(pgm_path.string(), pgm);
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

MapImage ReadMapYaml(const std::string& yaml_path) {
  const auto values = ReadFlatYaml(yaml_path);
  auto require = [&](const char* key) -> const YamlValue& {
    const auto it = values.find(key);
    if (it == values.end()) throw ParseError(yaml_path, 0, std::string("missing key '") + key + "'");
    return it->second;
  };
  const YamlValue& image = require("image");
  const YamlValue& res = require("resolution");
  const YamlValue& origin = require("origin");
  MapImage map;
  map.resolution = ParseYamlNumber(res.text, yaml_path, res.line, "resolution");
  if (map.resolution <= 0.0) throw ParseError(yaml_path, res.line, "resolution must be positive");

  std::string_view o = origin.text;
  if (o.size() < 2 || o.front() != '[' || o.back() != ']') {
    throw ParseError(yaml_path, origin.line, "origin must be a list [x, y, yaw]");
  }
  o = o.substr(1, o.size() - 2);
  std::vector<double> xyz;
  while (!o.empty()) {
    const auto comma = o.find(',');
    xyz.push_back(ParseYamlNumber(o.substr(0, comma), yaml_path, origin.line, "origin value"));
    o = comma == std::string_view::npos ? std::string_view{} : o.substr(comma + 1);
  }
  if (xyz.size() != 3) throw ParseError(yaml_path, origin.line, "origin must have 3 values");
  if (std::abs(xyz[2]) > 1e-9) {
    throw ParseError(yaml_path, origin.line, "rotated map origins (yaw != 0) are not supported");
  }
  map.origin = {xyz[0], xyz[1]};

  auto number_or = [&](const char* key, double fallback) {
    const auto it = values.find(key);
    return it == values.end() ? fallback
                              : ParseYamlNumber(it->second.text, yaml_path, it->second.line, key);
  };
  const double occ_th = number_or("occupied_thresh", 0.65);
  const double free_th = number_or("free_thresh", 0.196);
  if (!(free_th >= 0.0 && free_th < occ_th && occ_th <= 1.0)) {
    throw ParseError(yaml_path, 0, "need 0 <= free_thresh < occupied_thresh <= 1");
  }
  bool negate = false;
  if (const auto it = values.find("negate"); it != values.end()) {
    const std::string& t = it->second.text;
    if (t == "0" || t == "false") {
      negate = false;
    } else if (t == "1" || t == "true") {
      negate = true;
    } else {
      throw ParseError(yaml_path, it->second.line, "negate must be 0 or 1");
    }
  }
  std::string mode = "trinary";
  std::size_t mode_line = 0;
  if (const auto it = values.find("mode"); it != values.end()) {
    mode = it->second.text;
    mode_line = it->second.line;
  }
  if (mode != "trinary" && mode != "scale" && mode != "raw") {
    throw ParseError(yaml_path, mode_line, "unknown mode '" + mode + "'");
  }

  if (image.text.empty()) throw ParseError(yaml_path, image.line, "empty image path");
  std::filesystem::path image_path = image.text;
  if (image_path.is_relative()) image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  if (!std::filesystem::exists(image_path)) {
    throw ParseError(yaml_path, image.line, "map image not found: " + image_path.string());
  }
  GrayImage img;
  const std::string ext = image_path.extension().string();
  if (ext == ".png" || ext == ".PNG") {
    PngGray png = ReadPngGray(image_path.string());
    img = {png.width, png.height, std::move(png.pixels)};
  } else {
    img = ReadPgm(image_path.string());
  }

  map.width = img.width;
  map.height = img.height;
  map.cells.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int r = 0; r < img.height; ++r) {
    const unsigned char* in = img.pixels.data() + static_cast<std::size_t>(r) * img.width;
    std::int8_t* out = map.cells.data() + static_cast<std::size_t>(img.height - 1 - r) * img.width;
    for (int c = 0; c < img.width; ++c) {
      // nav2 map_io: occ = (255 - v) / 255 unless negated.
      const double shade = in[c] / 255.0;
      const double occ = negate ? shade : 1.0 - shade;
      std::int8_t v = -1;
      if (mode == "raw") {
        v = in[c] <= 100 ? static_cast<std::int8_t>(in[c]) : std::int8_t{-1};
      } else if (occ > occ_th) {
        v = 100;
      } else if (occ < free_th) {
        v = 0;
      } else if (mode == "scale") {
        v = static_cast<std::int8_t>(std::lround(99.0 * (occ - free_th) / (occ_th - free_th)));
      }
      out[c] = v;
    }
  }
  return map;
}

}  // namespace slam2d
