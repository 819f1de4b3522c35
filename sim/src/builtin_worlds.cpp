// SPDX-License-Identifier: MIT
#include "slam2d/sim/builtin_worlds.h"

#include <algorithm>
#include <cmath>

#include "slam2d/core/error.h"
#include "slam2d/sim/random.h"

namespace slam2d::sim {

namespace {

using V = Eigen::Vector2d;

void Wall(World& w, std::vector<V> pts) { w.polygons.push_back({std::move(pts), false, false, 0}); }
void Outline(World& w, std::vector<V> pts) {
  w.polygons.push_back({std::move(pts), true, false, 0});
}
void Box(World& w, double x0, double y0, double x1, double y1) {
  w.polygons.push_back({{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, true, true, 0});
}
void Pillar(World& w, double x, double y, double r) { w.pillars.push_back({{x, y}, r, 0}); }
void Tour(World& w, std::initializer_list<V> pts) {
  for (const V& p : pts) {
    w.waypoints.push_back(p);
    w.waypoint_lines.push_back(0);
  }
}

/// A straight wall from a to b with door gaps; each door is (distance of its centre from a, width).
void WallWithDoors(World& w, const V& a, const V& b, std::vector<std::pair<double, double>> doors) {
  std::sort(doors.begin(), doors.end());
  const double len = (b - a).norm();
  const V dir = (b - a) / len;
  double s = 0.0;
  for (const auto& [centre, width] : doors) {
    const double s0 = centre - width / 2.0;
    if (s0 > s + 1e-9) Wall(w, {a + s * dir, a + s0 * dir});
    s = centre + width / 2.0;
  }
  if (len > s + 1e-9) Wall(w, {a + s * dir, b});
}

World Office() {
  World w;
  w.name = "office";
  Outline(w, {{0, 0}, {24, 0}, {24, 16}, {0, 16}});
  // Block A [2, 11] x [2, 14]: four rooms, each with one door.
  WallWithDoors(w, {2, 2}, {11, 2}, {{2.2, 1.0}});    // A1 door to the bottom corridor
  WallWithDoors(w, {11, 2}, {11, 14}, {{3.0, 1.0}});  // A2 door to the middle corridor
  WallWithDoors(w, {11, 14}, {2, 14}, {{2.0, 1.0}});  // A4 door to the top corridor
  WallWithDoors(w, {2, 14}, {2, 2}, {{2.5, 1.0}});    // A3 door to the left corridor
  Wall(w, {{6.5, 2}, {6.5, 14}});
  Wall(w, {{2, 8}, {11, 8}});
  Box(w, 2.3, 6.8, 3.5, 7.7);    // A1 desk
  Box(w, 9.8, 2.3, 10.7, 3.3);   // A2 shelf
  Box(w, 2.5, 12.5, 4.0, 13.5);  // A3 table
  Box(w, 7.0, 12.3, 8.0, 13.6);  // A4 cabinet
  // Block B [13, 22] x [2, 14]: a lab with two doors and pillars, three rooms above it.
  WallWithDoors(w, {13, 2}, {22, 2}, {{6.5, 1.2}});               // lab door to the bottom corridor
  WallWithDoors(w, {22, 2}, {22, 14}, {{8.5, 1.0}});              // B4 door to the right corridor
  WallWithDoors(w, {22, 14}, {13, 14}, {{4.5, 1.0}});             // B3 door to the top corridor
  WallWithDoors(w, {13, 14}, {13, 2}, {{2.0, 1.0}, {9.5, 1.2}});  // B2 door, lab door
  Wall(w, {{13, 7}, {22, 7}});
  Wall(w, {{16, 7}, {16, 14}});
  Wall(w, {{19, 7}, {19, 14}});
  Pillar(w, 16.0, 6.0, 0.2);
  Pillar(w, 18.5, 6.0, 0.2);
  Box(w, 20.5, 5.6, 21.7, 6.7);    // lab bench
  Box(w, 14.0, 8.0, 15.0, 9.0);    // B2 desk
  Box(w, 16.3, 8.0, 17.0, 9.5);    // B3 shelf
  Box(w, 19.5, 12.5, 21.5, 13.5);  // B4 table
  // Cabinets in the corridors.
  Box(w, 5.0, 0.0, 6.2, 0.4);
  Box(w, 23.6, 6.0, 24.0, 7.5);
  Box(w, 14.0, 15.6, 15.5, 16.0);
  w.start = Pose2(1.0, 1.0, 0.0);
  Tour(w, {
              {4.2, 1},   {4.2, 3},    {4.2, 5.5},  {4.2, 3},
              {4.2, 1},  // into A1 and out
              {12, 1},    {12, 5},     {10, 5},     {8.75, 5},
              {12, 5},  // A2 from the middle corridor
              {12, 15},   {9, 15},     {9, 13},     {8.75, 11},
              {9, 15},                                          // A4 from the top corridor
              {1, 15},    {1, 11.5},                            // looking into A3
              {1, 1},                                           // loop A closed
              {19.5, 1},  {19.5, 3.5}, {14.5, 4.5}, {12, 4.5},  // through the lab
              {12, 15},   {17.5, 15},  {17.5, 13},  {17.5, 10.5},
              {17.5, 15},  // B3
              {23, 15},   {23, 10.5},  {21, 10.5},  {20.5, 10.5},
              {23, 10.5},                       // B4
              {23, 1},    {12, 1},     {1, 1},  // loop B closed, back at the start
          });
  return w;
}

World Corridor() {
  World w;
  w.name = "corridor";
  Outline(w, {{0, 0}, {80, 0}, {80, 2.2}, {0, 2.2}});
  w.start = Pose2(1.5, 1.1, 0.0);
  Tour(w, {{78.5, 1.1}, {77.5, 1.1}, {1.5, 1.1}});
  return w;
}

World Hall() {
  World w;
  w.name = "hall";
  Outline(w, {{0, 0}, {40, 0}, {40, 30}, {0, 30}});
  for (int i = 1; i <= 7; ++i) {
    for (int j = 1; j <= 5; ++j) Pillar(w, 5.0 * i, 5.0 * j, 0.3);
  }
  w.start = Pose2(2.5, 2.5, 0.0);
  Tour(w, {{37.5, 2.5},
           {37.5, 7.5},
           {2.5, 7.5},
           {2.5, 12.5},
           {37.5, 12.5},
           {37.5, 17.5},
           {2.5, 17.5},
           {2.5, 22.5},
           {37.5, 22.5},
           {37.5, 27.5},
           {2.5, 27.5},
           {2.5, 2.5}});
  return w;
}

/// A solid block with door recesses (depth 0.3 m, width 1.0-1.6 m) at irregular spacing.
void NotchedBlock(World& w, double x0, double y0, double x1, double y1, Rng& rng) {
  std::vector<V> pts;
  const V corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int side = 0; side < 4; ++side) {
    const V a = corners[side], b = corners[(side + 1) % 4];
    const double len = (b - a).norm();
    const V dir = (b - a) / len;
    const V inward(-dir.y(), dir.x());  // counter-clockwise: the inside is on the left
    pts.push_back(a);
    double s = 2.0 + rng.Uniform(0.0, 3.0);
    while (true) {
      const double width = rng.Uniform(1.0, 1.6);
      if (s + width > len - 1.5) break;
      const double depth = 0.3;
      pts.push_back(a + s * dir);
      pts.push_back(a + s * dir + depth * inward);
      pts.push_back(a + (s + width) * dir + depth * inward);
      pts.push_back(a + (s + width) * dir);
      s += width + rng.Uniform(3.0, 9.0);
    }
  }
  w.polygons.push_back({std::move(pts), true, true, 0});
}

World Building() {
  World w;
  w.name = "building";
  Outline(w, {{0, 0}, {60, 0}, {60, 40}, {0, 40}});
  Rng rng(20240607);  // fixed: the layout never changes
  const double xs[4] = {1.25, 20.0, 40.0, 58.75};
  const double ys[3] = {1.25, 20.0, 38.75};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j)
      NotchedBlock(w, xs[i] + 1.25, ys[j] + 1.25, xs[i + 1] - 1.25, ys[j + 1] - 1.25, rng);
  }
  Pillar(w, 20.0, 20.0, 0.35);  // in the central crossings
  Pillar(w, 40.0, 20.0, 0.35);
  w.start = Pose2(1.25, 1.25, 0.0);
  Tour(w, {{58.75, 1.25},
           {58.75, 38.75},
           {1.25, 38.75},
           {1.25, 1.25},  // the 190 m outer loop
           {20, 1.25},
           {20, 18.8},
           {21.2, 20},
           {38.8, 20},
           {40, 21.2},
           {40, 38.75},
           {20, 38.75},
           {20, 21.2},
           {18.8, 20},
           {1.25, 20},
           {1.25, 1.25},
           {10, 1.25}});
  return w;
}

}  // namespace

std::vector<std::string> BuiltinWorldNames() { return {"office", "corridor", "hall", "building"}; }

World BuiltinWorld(const std::string& name) {
  World w;
  if (name == "office") {
    w = Office();
  } else if (name == "corridor") {
    w = Corridor();
  } else if (name == "hall") {
    w = Hall();
  } else if (name == "building") {
    w = Building();
  } else {
    throw Error("unknown built-in world '" + name + "' (known: office, corridor, hall, building)");
  }
  ValidateWorld(w, "<built-in " + name + ">");
  return w;
}

}  // namespace slam2d::sim
