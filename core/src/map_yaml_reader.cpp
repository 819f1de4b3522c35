// SPDX-License-Identifier: MIT
// Reading ROS map_server / nav2 maps: the YAML (through yaml-cpp, whose headers stay in this
// file) and the PGM or PNG image it names, interpreted as nav2's map_io does.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"

namespace slam2d {
namespace {

/// A value of the YAML with the 1-based line it starts on (0 when yaml-cpp has no mark).
struct Entry {
  YAML::Node value;
  std::size_t line = 0;
};

/// The top-level `key: value` pairs of a map YAML, each key given at most once.
class MapYaml {
 public:
  explicit MapYaml(const std::string& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw ParseError(path, 0, "cannot open map YAML");
    YAML::Node root;
    try {
      root = YAML::Load(in);
    } catch (const YAML::Exception& e) {
      throw ParseError(path, e.mark.line + 1, "bad YAML: " + e.msg);
    }
    if (root.IsNull()) throw ParseError(path, 0, "empty map YAML (need image, resolution, origin)");
    if (!root.IsMap()) throw ParseError(path, LineOf(root, 0), "expected `key: value` lines");
    for (const auto& kv : root) {
      const std::size_t line = LineOf(kv.first, 0);
      if (!kv.first.IsScalar()) throw ParseError(path, line, "a key must be a plain name");
      const std::string key = kv.first.Scalar();
      if (!entries_.emplace(key, Entry{kv.second, LineOf(kv.second, line)}).second) {
        throw ParseError(path, line, "duplicate key '" + key + "'");
      }
    }
  }

  const Entry* Find(const char* key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : &it->second;
  }
  const Entry& Require(const char* key) const {
    const Entry* e = Find(key);
    if (e == nullptr) throw ParseError(path_, 0, std::string("missing key '") + key + "'");
    return *e;
  }
  /// A plain scalar value's text (quotes removed by YAML).
  std::string Text(const Entry& e, const char* what) const {
    if (!e.value.IsScalar())
      throw ParseError(path_, e.line, std::string(what) + " must be a value");
    return e.value.Scalar();
  }
  double Number(const YAML::Node& node, std::size_t line, const char* what) const {
    const std::string text = node.IsScalar() ? node.Scalar() : std::string();
    double v = 0.0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() ||
        !std::isfinite(v)) {
      throw ParseError(path_, line, std::string("bad ") + what + " '" + text + "'");
    }
    return v;
  }
  double NumberOr(const char* key, double fallback) const {
    const Entry* e = Find(key);
    return e == nullptr ? fallback : Number(e->value, e->line, key);
  }
  std::size_t LineOr0(const char* key) const {
    const Entry* e = Find(key);
    return e == nullptr ? 0 : e->line;
  }
  const std::string& path() const { return path_; }

 private:
  static std::size_t LineOf(const YAML::Node& node, std::size_t fallback) {
    const int line = node.Mark().line;
    return line < 0 ? fallback : static_cast<std::size_t>(line) + 1;
  }

  std::string path_;
  std::map<std::string, Entry> entries_;
};

/// What the YAML says about the map, checked.
struct MapYamlFields {
  std::filesystem::path image;
  double resolution = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  std::string mode = "trinary";
};

Eigen::Vector2d ReadOrigin(const MapYaml& yaml) {
  const Entry& origin = yaml.Require("origin");
  if (!origin.value.IsSequence()) {
    throw ParseError(yaml.path(), origin.line, "origin must be a list [x, y, yaw]");
  }
  if (origin.value.size() != 3)
    throw ParseError(yaml.path(), origin.line, "origin must have 3 values");
  double xyz[3];
  for (std::size_t i = 0; i < 3; ++i)
    xyz[i] = yaml.Number(origin.value[i], origin.line, "origin value");
  if (std::abs(xyz[2]) > 1e-9) {
    throw ParseError(yaml.path(), origin.line, "rotated map origins (yaw != 0) are not supported");
  }
  return {xyz[0], xyz[1]};
}

MapYamlFields ReadFields(const MapYaml& yaml) {
  const std::string& path = yaml.path();
  MapYamlFields f;
  const Entry& image = yaml.Require("image");
  const Entry& res = yaml.Require("resolution");
  f.resolution = yaml.Number(res.value, res.line, "resolution");
  if (f.resolution <= 0.0) throw ParseError(path, res.line, "resolution must be positive");
  f.origin = ReadOrigin(yaml);
  f.occupied_thresh = yaml.NumberOr("occupied_thresh", f.occupied_thresh);
  f.free_thresh = yaml.NumberOr("free_thresh", f.free_thresh);
  if (!(f.free_thresh >= 0.0 && f.free_thresh < f.occupied_thresh && f.occupied_thresh <= 1.0)) {
    const std::size_t line = std::max(yaml.LineOr0("free_thresh"), yaml.LineOr0("occupied_thresh"));
    throw ParseError(path, line, "need 0 <= free_thresh < occupied_thresh <= 1");
  }
  if (const Entry* e = yaml.Find("negate")) {
    const std::string t = yaml.Text(*e, "negate");
    if (t != "0" && t != "1" && t != "false" && t != "true") {
      throw ParseError(path, e->line, "negate must be 0 or 1");
    }
    f.negate = t == "1" || t == "true";
  }
  if (const Entry* e = yaml.Find("mode")) {
    f.mode = yaml.Text(*e, "mode");
    if (f.mode != "trinary" && f.mode != "scale" && f.mode != "raw") {
      throw ParseError(path, e->line, "unknown mode '" + f.mode + "'");
    }
  }
  const std::string name = yaml.Text(image, "image");
  if (name.empty()) throw ParseError(path, image.line, "empty image path");
  f.image = name;
  if (f.image.is_relative()) f.image = std::filesystem::path(path).parent_path() / f.image;
  if (!std::filesystem::exists(f.image)) {
    throw ParseError(path, image.line, "map image not found: " + f.image.string());
  }
  return f;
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
  if (magic != "P5" && magic != "P2")
    throw ParseError(path, 1, "not a PGM (magic '" + magic + "')");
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
      throw ParseError(path, 0,
                       "PGM truncated: expected " + std::to_string(raw.size()) +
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

/// The image's shades as occupancy values (nav2 map_io: occ = (255 - v) / 255 unless negated).
MapImage Interpret(const GrayImage& img, const MapYamlFields& f) {
  MapImage map;
  map.resolution = f.resolution;
  map.origin = f.origin;
  map.width = img.width;
  map.height = img.height;
  map.cells.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int r = 0; r < img.height; ++r) {
    const unsigned char* in = img.pixels.data() + static_cast<std::size_t>(r) * img.width;
    std::int8_t* out = map.cells.data() + static_cast<std::size_t>(img.height - 1 - r) * img.width;
    for (int c = 0; c < img.width; ++c) {
      const double shade = in[c] / 255.0;
      const double occ = f.negate ? shade : 1.0 - shade;
      std::int8_t v = -1;
      if (f.mode == "raw") {
        v = in[c] <= 100 ? static_cast<std::int8_t>(in[c]) : std::int8_t{-1};
      } else if (occ > f.occupied_thresh) {
        v = 100;
      } else if (occ < f.free_thresh) {
        v = 0;
      } else if (f.mode == "scale") {
        v = static_cast<std::int8_t>(
            std::lround(99.0 * (occ - f.free_thresh) / (f.occupied_thresh - f.free_thresh)));
      }
      out[c] = v;
    }
  }
  return map;
}

}  // namespace

MapImage ReadMapYaml(const std::string& yaml_path) {
  const MapYamlFields f = ReadFields(MapYaml(yaml_path));
  const std::string ext = f.image.extension().string();
  if (ext == ".png" || ext == ".PNG") {
    PngGray png = ReadPngGray(f.image.string());
    return Interpret({png.width, png.height, std::move(png.pixels)}, f);
  }
  return Interpret(ReadPgm(f.image.string()), f);
}

}  // namespace slam2d
