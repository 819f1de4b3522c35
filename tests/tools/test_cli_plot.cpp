// SPDX-License-Identifier: MIT
// `slam2d eval --plot PREFIX` end to end: the six files, each SVG a valid XML document with its
// labels, legend and one polyline per trajectory (one point per pose), and the trajectory PNG
// inked where a known pose falls by the axis mapping read back from the SVG's ticks.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_slam2d.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/pose2.h"
#include "slam2d/core/trajectory.h"

namespace {

namespace fs = std::filesystem;
using slam2d::testing::RunSlam2d;

struct SvgFacts {
  std::set<std::string> texts;
  std::vector<std::size_t> polyline_points;  ///< per <polyline>, in order
  int images = 0, rects = 0;
  // Tick marks followed by their label: (pixel, value) for x and for y.
  std::vector<std::pair<double, double>> x_ticks, y_ticks;
};

void Walk(const tinyxml2::XMLElement* e, SvgFacts& f) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name == "text" && e->GetText() != nullptr) f.texts.insert(e->GetText());
    if (name == "image") ++f.images;
    if (name == "rect") ++f.rects;
    if (name == "polyline") {
      std::istringstream is(e->Attribute("points"));
      std::string xy;
      std::size_t n = 0;
      while (is >> xy) ++n;
      f.polyline_points.push_back(n);
    }
    const tinyxml2::XMLElement* next = e->NextSiblingElement();
    if (name == "line" && next != nullptr && std::string(next->Name()) == "text") {
      const double x1 = e->DoubleAttribute("x1"), x2 = e->DoubleAttribute("x2");
      const double y1 = e->DoubleAttribute("y1"), y2 = e->DoubleAttribute("y2");
      char* end = nullptr;
      const double value = std::strtod(next->GetText(), &end);
      if (*end == '\0' && x1 == x2 && std::abs(y2 - y1 - 5) < 1e-9)
        f.x_ticks.push_back({x1, value});
      if (*end == '\0' && y1 == y2 && std::abs(x2 - x1 - 5) < 1e-9)
        f.y_ticks.push_back({y1, value});
    }
    Walk(e->FirstChildElement(), f);
  }
}

SvgFacts ReadSvg(const fs::path& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path << ": " << doc.ErrorStr();
  SvgFacts f;
  if (doc.RootElement() != nullptr) Walk(doc.RootElement()->FirstChildElement(), f);
  return f;
}

/// value -> pixel from the first and last tick.
double Map(const std::vector<std::pair<double, double>>& ticks, double v) {
  const auto& [p0, v0] = ticks.front();
  const auto& [p1, v1] = ticks.back();
  return p0 + (v - v0) / (v1 - v0) * (p1 - p0);
}

TEST(CliPlot, EvalWritesTrajectoryErrorAndRelationFiguresAPersonReads) {
  const fs::path dir = fs::temp_directory_path() / "slam2d_cli_plot";
  fs::remove_all(dir);
  fs::create_directories(dir / "run");
  // Ground truth: an 8 x 5 m loop, 0.5 s apart; the estimate: the same poses in another frame.
  slam2d::Trajectory gt, est;
  const slam2d::Pose2 T(5.0, -2.0, 0.3);
  for (int i = 0; i < 52; ++i) {
    const double s = i * 0.5;  // m along the loop (26 m)
    const double x = s < 8 ? s : s < 13 ? 8 : s < 21 ? 21 - s : 0;
    const double y = s < 8 ? 0 : s < 13 ? s - 8 : s < 21 ? 5 : 26 - s;
    gt.push_back({100.0 + 0.5 * i, slam2d::Pose2(x, y, 0.1 * i)});
    est.push_back({100.0 + 0.5 * i, T * gt.back().pose});
  }
  slam2d::WriteTum((dir / "gt.tum").string(), gt);
  slam2d::WriteTum((dir / "run" / "trajectory.tum").string(), est);
  slam2d::MapImage map;  // all free, around the estimate
  map.origin = {-2.0, -5.0};
  map.resolution = 0.1;
  map.width = 160;
  map.height = 160;
  map.cells.assign(160 * 160, 0);
  slam2d::WriteMapPgmYaml((dir / "run" / "map").string(), map);
  {
    std::ofstream rel(dir / "rel.txt");
    rel.precision(12);
    for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
      const slam2d::Pose2 d = gt[i].pose.between(gt[i + 1].pose);
      rel << gt[i].timestamp << " " << gt[i + 1].timestamp << " " << d.x() + 0.01 * (i % 3) << " "
          << d.y() << " 0 0 0 " << d.theta() << "\n";
    }
  }
  const std::string prefix = (dir / "p").string();
  const auto r = RunSlam2d("eval " + (dir / "run").string() + " --gt " + (dir / "gt.tum").string() +
                           " --relations " + (dir / "rel.txt").string() + " --plot " + prefix);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* name : {"trajectory", "error", "relations"}) {
    for (const char* ext : {".png", ".svg"}) {
      EXPECT_TRUE(fs::exists(prefix + "_" + name + ext)) << name << ext;
    }
  }

  const SvgFacts traj = ReadSvg(prefix + "_trajectory.svg");
  for (const char* t :
       {"x [m]", "y [m]", "ground truth", "map", "Trajectory and ground truth (SE(2)-aligned)"}) {
    EXPECT_TRUE(traj.texts.count(t)) << t;
  }
  EXPECT_EQ(traj.polyline_points, (std::vector<std::size_t>{52, 52}));
  EXPECT_EQ(traj.images, 1);
  ASSERT_GE(traj.x_ticks.size(), 2u);
  ASSERT_GE(traj.y_ticks.size(), 2u);

  const SvgFacts error = ReadSvg(prefix + "_error.svg");
  for (const char* t : {"time since the first pose [s]", "translational error [m]", "error"}) {
    EXPECT_TRUE(error.texts.count(t)) << t;
  }
  ASSERT_GE(error.polyline_points.size(), 1u);
  EXPECT_EQ(error.polyline_points[0], 52u);
  EXPECT_EQ(error.x_ticks.front().second, 0.0);  // seconds since the first stamp

  const SvgFacts rel = ReadSvg(prefix + "_relations.svg");
  for (const char* t : {"translational error [m]", "relations"}) EXPECT_TRUE(rel.texts.count(t));
  EXPECT_TRUE(std::any_of(rel.texts.begin(), rel.texts.end(),
                          [](const std::string& s) { return s.starts_with("51 relations"); }));

  // The PNG: its size, and the trajectory's ink where pose 20 (estimate frame) falls by the SVG's
  // axis mapping; the free map's white inside the loop.
  const slam2d::PngGray png = slam2d::ReadPngGray(prefix + "_trajectory.png");
  ASSERT_EQ(png.width, 900);
  ASSERT_EQ(png.height, 700);
  auto grey = [&](const Eigen::Vector2d& p) {
    const int col = static_cast<int>(Map(traj.x_ticks, p.x()));
    const int row = static_cast<int>(Map(traj.y_ticks, p.y()));
    return png.pixels[static_cast<std::size_t>(row) * png.width + col];
  };
  for (int i : {3, 20, 40}) EXPECT_LT(grey(est[i].pose.translation()), 200) << i;
  EXPECT_GT(grey(T * Eigen::Vector2d(4.0, 2.5)), 240);  // the loop's centre
  fs::remove_all(dir);
}

TEST(CliPlot, AnUnwritablePrefixFailsNamingTheFile) {
  const fs::path dir = fs::temp_directory_path() / "slam2d_cli_plot_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const slam2d::Trajectory t = {{1.0, slam2d::Pose2()}, {2.0, slam2d::Pose2(1, 0, 0)}};
  slam2d::WriteTum((dir / "est.tum").string(), t);
  const std::string prefix = (dir / "missing" / "p").string();
  const auto r = RunSlam2d("eval " + (dir / "est.tum").string() + " --gt " +
                           (dir / "est.tum").string() + " --plot " + prefix);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(prefix + "_trajectory.png"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "missing"));
  fs::remove_all(dir);
}

}  // namespace
