// SPDX-License-Identifier: MIT
// slam2d.Pipeline, slam2d.run, slam2d.Map, slam2d.default_config_yaml, and the module itself.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>

#include "bindings.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/config/pipeline_config_yaml.h"
#include "slam2d/config/stats_fields.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/pipeline/slam_pipeline.h"

namespace slam2d::python {
namespace {

/// The pipeline with the scans it was given (for the map) and its config.
class PyPipeline {
 public:
  explicit PyPipeline(const std::string& config_path)
      : config_(config_path.empty() ? DefaultPipelineConfig() : ReadPipelineConfig(config_path)),
        pipeline_(std::make_unique<SlamPipeline>(config_)) {}

  void AddScan(const LaserScan& scan, bool keep) {
    if (finished_) throw Error("Pipeline.add_scan: the pipeline has finished");
    pipeline_->AddScan(scan);
    if (keep) scans_.push_back(scan);
  }
  void Finish() {
    if (finished_) throw Error("Pipeline.finish: called twice");
    if (pipeline_->stats().scans == 0) throw Error("Pipeline.finish: no scan was added");
    pipeline_->Finish();
    finished_ = true;
  }
  bool finished() const { return finished_; }
  const SlamPipeline& pipeline() const { return *pipeline_; }
  const PipelineConfig& config() const { return config_; }

  /// The occupancy grid of the kept scans at their poses, as `slam2d run` draws map.pgm.
  MapImage Map(double resolution, bool keyframes_only) const {
    if (scans_.size() != pipeline_->stats().scans) {
      throw Error("Pipeline.map: the scans were not kept (keep_scans=False)");
    }
    const Trajectory trajectory = pipeline_->trajectory();
    std::vector<PosedScan> posed;
    if (keyframes_only) {
      for (std::size_t n = 0; n < pipeline_->graph().numNodes(); ++n) {
        const std::size_t i = pipeline_->keyframe_scan_index(n);
        posed.push_back({trajectory[i].pose, scans_[i]});
      }
    } else {
      for (std::size_t i = 0; i < scans_.size(); ++i)
        posed.push_back({trajectory[i].pose, scans_[i]});
    }
    OccupancyGridOptions options;
    options.resolution = resolution;
    options.max_range = config_.preprocess.max_range;
    return BuildOccupancyGrid(posed, options).ToMapImage();
  }

  py::dict Stats() const {
    const PipelineStats& s = pipeline_->stats();
    py::dict d;
    for (const StatsField& f : PipelineStatsFields()) {
      py::dict group = d;
      if (!f.group.empty()) {
        const py::str name(std::string(f.group));
        if (!d.contains(name)) d[name] = py::dict();
        group = d[name];
      }
      std::visit([&](auto member) { group[py::str(std::string(f.key))] = s.*member; }, f.member);
    }
    d["warnings"] = s.warnings;
    return d;
  }

 private:
  PipelineConfig config_;
  std::unique_ptr<SlamPipeline> pipeline_;
  std::vector<LaserScan> scans_;
  bool finished_ = false;
};

/// The keyframe nodes in node-id order (as keyframes.tum).
py::array_t<double> Keyframes(const PoseGraph& graph) {
  std::vector<Node> nodes = graph.nodes();
  std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.id < b.id; });
  Trajectory t;
  for (const Node& n : nodes) t.push_back({n.timestamp, n.pose});
  return TrajectoryToArray(t);
}

/// Reads the log and feeds its scans to `p`; progress(scans so far) every `every` scans.
void Feed(PyPipeline& p, const std::string& log, double max_range, bool keep,
          const std::function<void(std::size_t)>& progress, std::size_t every) {
  LogReadOptions options;
  options.carmen.flaser_max_range = max_range;
  LogReader reader(log, options);
  std::size_t n = 0;
  for (;;) {
    std::optional<CarmenRecord> record;
    try {
      record = reader.Next();
    } catch (const ParseError&) {
      continue;  // as `slam2d run` without --strict: skip the line
    }
    if (!record) break;
    if (auto* scan = std::get_if<LaserScan>(&*record)) {
      p.AddScan(*scan, keep);
      if (progress && ++n % every == 0) progress(n);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }
  if (p.pipeline().stats().scans == 0) throw Error(log + ": no laser scans in the log");
}

void BindMap(py::module_& m) {
  py::class_<MapImage>(m, "Map", "An occupancy grid (nav_msgs/OccupancyGrid convention)")
      .def_property_readonly(
          "occupancy",
          [](const MapImage& map) {
            py::array_t<std::int8_t> a({map.height, map.width});
            std::copy(map.cells.begin(), map.cells.end(), a.mutable_data());
            return a;
          },
          "height x width int8 array: row 0 at the smallest y, -1 unknown, 0 free .. 100 occupied")
      .def_readonly("resolution", &MapImage::resolution, "m per cell")
      .def_property_readonly(
          "origin",
          [](const MapImage& map) { return py::make_tuple(map.origin.x(), map.origin.y()); },
          "world (x, y) of the lower-left corner of cell (0, 0), m")
      .def_readonly("width", &MapImage::width)
      .def_readonly("height", &MapImage::height)
      .def(
          "_write",
          [](const MapImage& map, const std::string& prefix) { WriteMapPgmYaml(prefix, map); },
          py::arg("prefix"), "Writes PREFIX.pgm and PREFIX.yaml (ROS map_server), as slam2d run");
}

void BindPipelineClass(py::module_& m) {
  py::class_<PyPipeline>(m, "_Pipeline")
      .def(py::init<const std::string&>(), py::arg("config_path") = "")
      .def("add_scan", &PyPipeline::AddScan, py::arg("scan"), py::arg("keep") = true)
      .def("finish", &PyPipeline::Finish)
      .def_property_readonly("finished", &PyPipeline::finished)
      .def("feed", &Feed, py::arg("log"), py::arg("max_range") = 0.0, py::arg("keep") = true,
           py::arg("progress") = py::none(), py::arg("every") = 100)
      .def("trajectory",
           [](const PyPipeline& p) { return TrajectoryToArray(p.pipeline().trajectory()); })
      .def("keyframes", [](const PyPipeline& p) { return Keyframes(p.pipeline().graph()); })
      .def("loop_closures",
           [](const PyPipeline& p) {
             py::list out;
             for (const LoopClosure& c : p.pipeline().loop_closures()) {
               out.append(py::make_tuple(c.from.value, c.to.value));
             }
             return out;
           })
      .def("stats", &PyPipeline::Stats)
      .def("map", &PyPipeline::Map, py::arg("resolution") = 0.05, py::arg("keyframes_only") = false)
      .def("config_yaml", [](const PyPipeline& p) {
        std::ostringstream os;
        PrintPipelineConfig(os, p.config());
        return os.str();
      });
}

}  // namespace

void BindPipeline(py::module_& m) {
  BindMap(m);
  BindPipelineClass(m);
  m.def(
      "default_config_yaml",
      [] {
        std::ostringstream os;
        PrintPipelineConfig(os, DefaultPipelineConfig());
        return os.str();
      },
      "Every pipeline parameter with its default and meaning, as YAML (slam2d run --print-config)");
}

}  // namespace slam2d::python

PYBIND11_MODULE(_slam2d, m) {
  namespace py = pybind11;
  m.doc() = "slam2d: graph-based 2-D lidar SLAM (the compiled part; use the package slam2d)";
  py::register_exception<slam2d::Error>(m, "Error", PyExc_RuntimeError);
  slam2d::python::BindLog(m);
  slam2d::python::BindPipeline(m);
  slam2d::python::BindEval(m);
}
