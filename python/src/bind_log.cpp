// SPDX-License-Identifier: MIT
// slam2d.Scan, slam2d.LogReader, slam2d.read_tum / write_tum / read_relations.
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <variant>

#include "bindings.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/laser_scan.h"
#include "slam2d/core/relations.h"

namespace slam2d::python {
namespace {

using PoseTuple = std::tuple<double, double, double>;

PoseTuple ToTuple(const Pose2& p) { return {p.x(), p.y(), p.theta()}; }
Pose2 FromTuple(const PoseTuple& t) { return {std::get<0>(t), std::get<1>(t), std::get<2>(t)}; }

py::array_t<float> RangesArray(const LaserScan& scan) {
  py::array_t<float> a(static_cast<py::ssize_t>(scan.ranges.size()));
  std::copy(scan.ranges.begin(), scan.ranges.end(), a.mutable_data());
  return a;
}

void SetRanges(LaserScan& scan,
               const py::array_t<float, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 1) throw py::value_error("Scan.ranges: a 1-D array of ranges (m) is needed");
  scan.ranges.assign(a.data(), a.data() + a.shape(0));
}

/// Iterates over a log's laser scans; other records (odometry, parameters) are skipped, the
/// odometry being in each scan. Bad lines are skipped and counted (strict: raised).
class PyLogReader {
 public:
  PyLogReader(const std::string& path, double max_range, bool strict, const std::string& scan_topic,
              const std::string& odom_topic)
      : strict_(strict), reader_(path, Options(max_range, scan_topic, odom_topic)) {}

  std::optional<LaserScan> Next() {
    for (;;) {
      std::optional<CarmenRecord> record;
      try {
        record = reader_.Next();
      } catch (const ParseError& e) {
        if (strict_) throw;
        ++bad_lines_;
        if (bad_examples_.size() < 5) bad_examples_.push_back(e.what());
        continue;
      }
      if (!record) return std::nullopt;
      if (auto* scan = std::get_if<LaserScan>(&*record)) return std::move(*scan);
    }
  }

  std::string format() const { return std::string(ToString(reader_.format())); }
  std::size_t badLines() const { return bad_lines_ + reader_.skippedScans(); }
  std::vector<std::string> warnings() const {
    std::vector<std::string> all = bad_examples_;
    for (const std::string& w : reader_.warnings()) all.push_back(w);
    return all;
  }
  std::string description() const { return reader_.description(); }

 private:
  static LogReadOptions Options(double max_range, const std::string& scan_topic,
                                const std::string& odom_topic) {
    LogReadOptions o;
    o.carmen.flaser_max_range = max_range;
    o.bag.scan_topic = scan_topic;
    o.bag.odom_topic = odom_topic;
    return o;
  }

  bool strict_;
  LogReader reader_;
  std::size_t bad_lines_ = 0;
  std::vector<std::string> bad_examples_;
};

void BindScan(py::module_& m) {
  py::class_<LaserScan>(m, "Scan",
                        "One planar laser scan: beam i has bearing angle_min + i * "
                        "angle_increment (rad, counter-clockwise, sensor frame)")
      .def(py::init<>())
      .def_readwrite("timestamp", &LaserScan::timestamp, "ipc timestamp, s")
      .def_readwrite("angle_min", &LaserScan::angle_min, "bearing of beam 0, rad")
      .def_readwrite("angle_increment", &LaserScan::angle_increment, "rad between beams")
      .def_readwrite("max_range", &LaserScan::max_range,
                     "readings >= this are no return (0 = unknown), m")
      .def_property("ranges", &RangesArray, &SetRanges, "ranges, m (float32 array; a copy)")
      .def_property(
          "pose", [](const LaserScan& s) { return ToTuple(s.pose); },
          [](LaserScan& s, const PoseTuple& t) { s.pose = FromTuple(t); },
          "(x, y, theta) the log stored with the scan (raw logs: the odometry), m, m, rad")
      .def_property(
          "odometry", [](const LaserScan& s) { return ToTuple(s.odometry); },
          [](LaserScan& s, const PoseTuple& t) { s.odometry = FromTuple(t); },
          "odometry pose (x, y, theta) at the scan, m, m, rad")
      .def_property(
          "sensor_offset", [](const LaserScan& s) { return ToTuple(s.sensor_offset); },
          [](LaserScan& s, const PoseTuple& t) { s.sensor_offset = FromTuple(t); },
          "T_robot_sensor as (x, y, theta)")
      .def_readwrite("sensor", &LaserScan::sensor, "record type (FLASER, ROBOTLASER1, ...)")
      .def("__repr__", [](const LaserScan& s) {
        return "<slam2d.Scan t=" + std::to_string(s.timestamp) +
               " beams=" + std::to_string(s.ranges.size()) + ">";
      });
}

}  // namespace

py::array_t<double> TrajectoryToArray(const Trajectory& trajectory) {
  py::array_t<double> a({static_cast<py::ssize_t>(trajectory.size()), py::ssize_t{4}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    v(r, 0) = trajectory[i].timestamp;
    v(r, 1) = trajectory[i].pose.x();
    v(r, 2) = trajectory[i].pose.y();
    v(r, 3) = trajectory[i].pose.theta();
  }
  return a;
}

Trajectory ArrayToTrajectory(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(1) != 4) {
    throw py::value_error("a trajectory is an N x 4 array of (t, x, y, theta)");
  }
  auto v = a.unchecked<2>();
  Trajectory t;
  t.reserve(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    t.push_back({v(i, 0), Pose2(v(i, 1), v(i, 2), v(i, 3))});
  return t;
}

void BindLog(py::module_& m) {
  BindScan(m);
  py::class_<PyLogReader>(m, "_LogReader",
                          "Reads a laser log: CARMEN (.clf/.log, optionally .gz), ROS 1 bag, MCAP "
                          "or rosbag2 folder (told apart by their first bytes); iterating gives "
                          "its Scans in log order")
      .def(py::init<const std::string&, double, bool, const std::string&, const std::string&>(),
           py::arg("path"), py::arg("max_range") = 0.0, py::arg("strict") = false,
           py::arg("scan_topic") = "", py::arg("odom_topic") = "")
      .def("__iter__", [](PyLogReader& r) -> PyLogReader& { return r; })
      .def("__next__",
           [](PyLogReader& r) {
             std::optional<LaserScan> s = r.Next();
             if (!s) throw py::stop_iteration();
             return std::move(*s);
           })
      .def_property_readonly("format", &PyLogReader::format, "carmen, ros1 bag, mcap, ...")
      .def_property_readonly("bad_lines", &PyLogReader::badLines,
                             "lines or bag scans skipped as unreadable so far")
      .def_property_readonly("warnings", &PyLogReader::warnings)
      .def_property_readonly("description", &PyLogReader::description);

  m.def(
      "_read_tum", [](const std::string& path) { return TrajectoryToArray(ReadTum(path)); },
      py::arg("path"), "A TUM trajectory file as an N x 4 array (t, x, y, theta)");
  m.def(
      "_write_tum",
      [](const std::string& path,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
        WriteTum(path, ArrayToTrajectory(a));
      },
      py::arg("path"), py::arg("trajectory"), "Writes an N x 4 (t, x, y, theta) array as TUM");
  m.def(
      "_read_relations",
      [](const std::string& path) {
        const std::vector<Relation> rel = ReadRelations(path);
        py::array_t<double> a({static_cast<py::ssize_t>(rel.size()), py::ssize_t{5}});
        auto v = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < rel.size(); ++i) {
          const auto r = static_cast<py::ssize_t>(i);
          v(r, 0) = rel[i].t1;
          v(r, 1) = rel[i].t2;
          v(r, 2) = rel[i].T_1_2.x();
          v(r, 3) = rel[i].T_1_2.y();
          v(r, 4) = rel[i].T_1_2.theta();
        }
        return a;
      },
      py::arg("path"), "A relations file as an M x 5 array (t1, t2, x, y, theta of T_1_2)");
}

}  // namespace slam2d::python
