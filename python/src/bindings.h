// SPDX-License-Identifier: MIT
// The Python module's parts, each binding one area of slam2d (pybind11 stays in python/).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "slam2d/core/trajectory.h"

namespace slam2d::python {

namespace py = pybind11;

/// Scans, the log reader, TUM and relations files.
void BindLog(py::module_& m);
/// The pipeline, its config and the map.
void BindPipeline(py::module_& m);
/// Relations metric, ATE, RPE.
void BindEval(py::module_& m);

/// A trajectory as an N x 4 array of (t, x, y, theta): s, m, m, rad.
py::array_t<double> TrajectoryToArray(const Trajectory& trajectory);
/// The inverse; throws ValueError unless the array is N x 4.
Trajectory ArrayToTrajectory(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a);

}  // namespace slam2d::python
