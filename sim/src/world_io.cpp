// SPDX-License-Identifier: MIT
// The world text format (see world.h).
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/sim/world.h"

namespace slam2d::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

double Number(std::string_view f, const std::string& file, std::size_t line) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v)) {
    throw ParseError(file, line, "expected a number, found '" + std::string(f) + "'");
  }
  return v;
}

std::vector<Eigen::Vector2d> Points(const std::vector<std::string_view>& f, const std::string& file,
                                    std::size_t line) {
  if ((f.size() - 1) % 2 != 0) {
    throw ParseError(file, line,
                     "'" + std::string(f[0]) + "' needs x y pairs, found an odd count of numbers");
  }
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 1; i + 1 < f.size(); i += 2) {
    pts.emplace_back(Number(f[i], file, line), Number(f[i + 1], file, line));
  }
  return pts;
}

void ExpectCount(const std::vector<std::string_view>& f, std::size_t n, const char* usage,
                 const std::string& file, std::size_t line) {
  if (f.size() != n) {
    throw ParseError(
        file, line,
        "expected '" + std::string(usage) + "', found " + std::to_string(f.size() - 1) + " values");
  }
}

std::string Num(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

}  // namespace

World ParseWorld(const std::string& text, const std::string& file) {
  World world;
  bool have_start = false;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    const auto f = Fields(line);
    if (f.empty()) continue;
    const std::string_view key = f[0];
    if (key == "name") {
      ExpectCount(f, 2, "name NAME", file, line_no);
      world.name = std::string(f[1]);
    } else if (key == "wall" || key == "polygon" || key == "solid") {
      Polygon poly;
      poly.points = Points(f, file, line_no);
      poly.closed = key != "wall";
      poly.solid = key == "solid";
      poly.line = line_no;
      world.polygons.push_back(std::move(poly));
    } else if (key == "box") {
      ExpectCount(f, 5, "box xmin ymin xmax ymax", file, line_no);
      const double x0 = Number(f[1], file, line_no), y0 = Number(f[2], file, line_no);
      const double x1 = Number(f[3], file, line_no), y1 = Number(f[4], file, line_no);
      if (!(x1 > x0 && y1 > y0))
        throw ParseError(file, line_no, "box needs xmin < xmax and ymin < ymax");
      world.polygons.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true, true, line_no});
    } else if (key == "pillar") {
      ExpectCount(f, 4, "pillar cx cy radius", file, line_no);
      world.pillars.push_back({{Number(f[1], file, line_no), Number(f[2], file, line_no)},
                               Number(f[3], file, line_no),
                               line_no});
    } else if (key == "start") {
      ExpectCount(f, 4, "start x y heading_deg", file, line_no);
      if (have_start) throw ParseError(file, line_no, "second 'start' line");
      have_start = true;
      world.start = Pose2(Number(f[1], file, line_no), Number(f[2], file, line_no),
                          Number(f[3], file, line_no) * kDegToRad);
      world.start_line = line_no;
    } else if (key == "waypoint") {
      ExpectCount(f, 3, "waypoint x y", file, line_no);
      world.waypoints.emplace_back(Number(f[1], file, line_no), Number(f[2], file, line_no));
      world.waypoint_lines.push_back(line_no);
    } else {
      throw ParseError(
          file, line_no,
          "unknown item '" + std::string(key) +
              "' (expected name, wall, polygon, solid, box, pillar, start or waypoint)");
    }
  }
  if (world.polygons.empty() && world.pillars.empty())
    throw ParseError(file, 0, "world has no walls");
  if (!have_start) throw ParseError(file, 0, "world has no 'start x y heading_deg' line");
  ValidateWorld(world, file);
  return world;
}

World ReadWorld(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open world file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ParseError(path, 0, "read error");
  return ParseWorld(text.str(), path);
}

std::string FormatWorld(const World& world) {
  // Appended piece by piece (long operator+ chains trip a GCC 12 -Wrestrict false positive).
  std::string out = "# slam2d world: units m, headings in degrees\n";
  auto item = [&out](const char* key, std::initializer_list<double> values) {
    out.append(key);
    for (double v : values) {
      out.push_back(' ');
      out.append(Num(v));
    }
    out.push_back('\n');
  };
  if (!world.name.empty()) {
    out.append("name ");
    out.append(world.name);
    out.push_back('\n');
  }
  for (const Polygon& poly : world.polygons) {
    out.append(poly.solid ? "solid" : (poly.closed ? "polygon" : "wall"));
    for (const Eigen::Vector2d& p : poly.points) {
      out.push_back(' ');
      out.append(Num(p.x()));
      out.push_back(' ');
      out.append(Num(p.y()));
    }
    out.push_back('\n');
  }
  for (const Circle& c : world.pillars) item("pillar", {c.center.x(), c.center.y(), c.radius});
  item("start", {world.start.x(), world.start.y(), world.start.theta() / kDegToRad});
  for (const Eigen::Vector2d& w : world.waypoints) item("waypoint", {w.x(), w.y()});
  return out;
}

void WriteWorld(const std::string& path, const World& world) {
  WriteBytesAtomically(path, FormatWorld(world));
}

}  // namespace slam2d::sim
