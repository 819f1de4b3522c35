// SPDX-License-Identifier: MIT
// slam2d.relations_metric, slam2d.ate, slam2d.rpe: the eval library's metrics, as
// `slam2d eval --json` reports them.
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <string>

#include "bindings.h"
#include "slam2d/core/error.h"
#include "slam2d/eval/metrics.h"
#include "slam2d/eval/trajectory_errors.h"

namespace slam2d::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::dict StatsDict(const ErrorStatistics& s) {
  py::dict d;
  d["count"] = s.count;
  d["rmse"] = s.rmse;
  d["mean"] = s.mean;
  d["median"] = s.median;
  d["std"] = s.std;
  d["min"] = s.min;
  d["max"] = s.max;
  d["sse"] = s.sse;
  return d;
}

py::dict MeanStdDict(const MeanStd& s) {
  py::dict d;
  d["mean"] = s.mean;
  d["std"] = s.std;
  return d;
}

py::array_t<double> Vector(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::vector<Relation> ArrayToRelations(const Array& a) {
  if (a.ndim() != 2 || a.shape(1) != 5) {
    throw py::value_error("relations are an M x 5 array of (t1, t2, x, y, theta)");
  }
  auto v = a.unchecked<2>();
  std::vector<Relation> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    out.push_back({v(i, 0), v(i, 1), Pose2(v(i, 2), v(i, 3), v(i, 4))});
  }
  return out;
}

py::dict RelationsMetricDict(const Array& estimate, const Array& relations, double max_gap_s) {
  const RelationsMetric m = ComputeRelationsMetric(
      ArrayToTrajectory(estimate), ArrayToRelations(relations), {.max_gap_s = max_gap_s});
  py::array_t<double> errors({static_cast<py::ssize_t>(m.errors.size()), py::ssize_t{4}});
  auto e = errors.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.errors.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    e(r, 0) = m.errors[i].t1;
    e(r, 1) = m.errors[i].t2;
    e(r, 2) = m.errors[i].translation_m;
    e(r, 3) = m.errors[i].rotation_rad;
  }
  py::dict d;
  d["count"] = m.count;
  d["scored"] = m.scored;
  d["outside"] = m.outside;
  d["interpolated"] = m.interpolated;
  d["translation_m"] = py::dict(py::arg("abs") = MeanStdDict(m.translation_abs_m),
                                py::arg("squared") = MeanStdDict(m.translation_sq_m2));
  d["rotation_deg"] = py::dict(py::arg("abs") = MeanStdDict(m.rotation_abs_deg),
                               py::arg("squared") = MeanStdDict(m.rotation_sq_deg2));
  d["errors"] = errors;
  return d;
}

py::dict AteDict(const Array& estimate, const Array& ground_truth, bool align, double max_dt_s) {
  const AteResult a = ComputeAte(ArrayToTrajectory(estimate), ArrayToTrajectory(ground_truth),
                                 {.align = align, .max_dt_s = max_dt_s});
  py::dict d;
  d["estimate_poses"] = a.estimate_poses;
  d["gt_poses"] = a.ground_truth_poses;
  d["pairs"] = a.pairs.size();
  d["alignment"] = py::dict(py::arg("x") = a.T_gt_est.x(), py::arg("y") = a.T_gt_est.y(),
                            py::arg("theta") = a.T_gt_est.theta());
  d["translation_m"] = StatsDict(a.translation);
  d["rotation_deg"] = StatsDict(a.rotation);
  d["translation_errors_m"] = Vector(a.translation_m);
  d["rotation_errors_deg"] = Vector(a.rotation_deg);
  return d;
}

py::dict RpeDict(const Array& estimate, const Array& ground_truth, double delta,
                 const std::string& unit, bool all_pairs, double max_dt_s) {
  if (unit != "frames" && unit != "m") throw py::value_error("rpe: unit is 'frames' or 'm'");
  const RpeResult r = ComputeRpe(ArrayToTrajectory(estimate), ArrayToTrajectory(ground_truth),
                                 {.delta = delta,
                                  .unit = unit == "m" ? DeltaUnit::kMeters : DeltaUnit::kFrames,
                                  .all_pairs = all_pairs,
                                  .max_dt_s = max_dt_s});
  py::dict d;
  d["pairs"] = r.index_pairs.size();
  d["translation_m"] = StatsDict(r.translation);
  d["rotation_deg"] = StatsDict(r.rotation);
  d["translation_errors_m"] = Vector(r.translation_m);
  d["rotation_errors_deg"] = Vector(r.rotation_deg);
  return d;
}

}  // namespace

void BindEval(py::module_& m) {
  m.def("_relations_metric", &RelationsMetricDict, py::arg("estimate"), py::arg("relations"),
        py::arg("max_gap_s") = std::numeric_limits<double>::infinity());
  m.def("_ate", &AteDict, py::arg("estimate"), py::arg("ground_truth"), py::arg("align") = true,
        py::arg("max_dt_s") = 0.01);
  m.def("_rpe", &RpeDict, py::arg("estimate"), py::arg("ground_truth"), py::arg("delta") = 1.0,
        py::arg("unit") = "frames", py::arg("all_pairs") = false, py::arg("max_dt_s") = 0.01);
}

}  // namespace slam2d::python
