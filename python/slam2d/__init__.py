# SPDX-License-Identifier: MIT
"""slam2d: graph-based 2-D lidar SLAM from Python.

Read laser logs (CARMEN, ROS 1 bags, MCAP, rosbag2 folders), run the SLAM pipeline, get the
trajectory and the occupancy map as NumPy arrays, and score trajectories with the relations
metric (Kuemmerle et al. 2009), ATE and RPE (evo's definitions).

Units: seconds, metres, radians (the ATE/RPE rotation errors in degrees, as evo's). A
trajectory is an N x 4 float64 array of (t, x, y, theta): T_world_robot per scan.
"""
import json
import os
import tempfile

import numpy as np

from ._slam2d import Error, Map, Scan, default_config_yaml
from . import _slam2d

__all__ = ["Error", "LogReader", "Map", "Pipeline", "Scan", "ate", "default_config_yaml",
           "read_relations", "read_tum", "relations_metric", "rpe", "run", "write_tum"]
__version__ = "0.1.0"


class LogReader(_slam2d._LogReader):
    """Reads a laser log: CARMEN (.clf/.log, optionally .gz), ROS 1 bag, MCAP or rosbag2
    folder, told apart by their first bytes. Iterating gives its Scans in log order (the
    odometry is in each scan). Lines that cannot be read are skipped and counted in
    bad_lines; strict=True raises Error (FILE:LINE: what is wrong) instead. max_range: the
    FLASER "no return" range, m (0: inferred); scan_topic, odom_topic: for bags with several."""

    def __init__(self, path, max_range=0.0, strict=False, scan_topic="", odom_topic=""):
        super().__init__(os.fspath(path), max_range, strict, scan_topic, odom_topic)


def read_tum(path):
    """A TUM trajectory file as an N x 4 array (t, x, y, theta)."""
    return _slam2d._read_tum(os.fspath(path))


def write_tum(path, trajectory):
    """Writes an N x 4 (t, x, y, theta) array as a TUM file, as slam2d run writes them."""
    _slam2d._write_tum(os.fspath(path), trajectory)


def read_relations(path):
    """A relations file as an M x 5 array (t1, t2, x, y, theta of T_1_2)."""
    return _slam2d._read_relations(os.fspath(path))


def _write_map(self, prefix):
    """Writes PREFIX.pgm and PREFIX.yaml (ROS map_server), as slam2d run writes map.*."""
    self._write(os.fspath(prefix))


Map.write = _write_map


def _make_pipeline(config):
    """A compiled pipeline from None (the defaults), a YAML path or a {section: {key: value}}
    dict, read by the same parameter table as `slam2d run --config`."""
    if config is None:
        return _slam2d._Pipeline()
    if isinstance(config, (str, os.PathLike)):
        return _slam2d._Pipeline(os.fspath(config))
    if not isinstance(config, dict):
        raise TypeError("config: a dict {section: {key: value}}, a YAML path or None")
    # JSON is YAML: the dict goes through the config reader unchanged, one key a line.
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", prefix="slam2d-config-",
                                     delete=False) as f:
        json.dump(config, f, indent=2)
        path = f.name
    try:
        return _slam2d._Pipeline(path)
    except Error as e:
        raise Error(str(e).replace(path, "config dict")) from None
    finally:
        os.unlink(path)


class Pipeline:
    """The SLAM pipeline (slam2d::SlamPipeline): give it scans in log order, then finish().

    config: None (defaults), a YAML file as `slam2d run --config` takes, or a dict of the
    same sections and keys, e.g. {"loop_closure": {"enabled": False}}.
    """

    def __init__(self, config=None):
        self._p = _make_pipeline(config)

    def add_scan(self, scan, keep=True):
        """Processes the next Scan; keep=False does not keep it for map()."""
        self._p.add_scan(scan, keep)

    def feed(self, log, progress=None, every=100, keep_scans=True, max_range=0.0):
        """Adds every scan of a log (any format LogReader reads); lines that cannot be read
        are skipped. progress(n) is called every `every` scans."""
        self._p.feed(os.fspath(log), max_range, keep_scans, progress, every)

    def finish(self):
        """The final optimisation and the map's check of itself; call once at the end."""
        self._p.finish()

    @property
    def finished(self):
        return self._p.finished

    def trajectory(self):
        """One pose per scan: N x 4 (t, x, y, theta), what trajectory.tum holds."""
        return self._p.trajectory()

    def keyframes(self):
        """The optimised keyframe poses, K x 4 (t, x, y, theta), as keyframes.tum."""
        return self._p.keyframes()

    def loop_closures(self):
        """Accepted loop closures as (from node, to node) pairs."""
        return self._p.loop_closures()

    def stats(self):
        """The counters (int) and times (float, s) of report.json, grouped as there:
        {"scans": n, "keyframes": n, "loop_closures": {"accepted": n, ...}, ...}."""
        return self._p.stats()

    def map(self, resolution=0.05, keyframes_only=False):
        """The occupancy grid of the scans at their poses, as `slam2d run` writes map.pgm."""
        return self._p.map(resolution, keyframes_only)

    def config_yaml(self):
        """The configuration in use, as YAML."""
        return self._p.config_yaml()


def run(log, config=None, progress=None, every=100, keep_scans=True, max_range=0.0):
    """SLAM on a whole log, as `slam2d run` does: returns the finished Pipeline."""
    p = Pipeline(config)
    p.feed(log, progress=progress, every=every, keep_scans=keep_scans, max_range=max_range)
    p.finish()
    return p


def _trajectory(x):
    if isinstance(x, Pipeline):
        return x.trajectory()
    if isinstance(x, (str, os.PathLike)):
        path = os.fspath(x)
        if os.path.isdir(path):  # a `slam2d run` output folder
            path = os.path.join(path, "trajectory.tum")
        return read_tum(path)
    return np.asarray(x, dtype=np.float64)


def relations_metric(estimate, relations, max_gap_s=float("inf")):
    """The relations metric (Kuemmerle et al. 2009, Cartographer's definition) of `estimate`
    (Pipeline, N x 4 array, TUM file or run folder) against relations (file or M x 5 array of
    t1, t2, x, y, theta). As `slam2d eval --relations`, plus the per-relation errors
    (t1, t2, translation m, rotation rad)."""
    if isinstance(relations, (str, os.PathLike)):
        relations = read_relations(os.fspath(relations))
    return _slam2d._relations_metric(_trajectory(estimate), np.asarray(relations, np.float64),
                                     max_gap_s)


def ate(estimate, ground_truth, align=True, max_dt_s=0.01):
    """Absolute trajectory error (evo_ape; SE(2) Umeyama alignment unless align=False), as
    `slam2d eval --gt` reports it under "ate", plus the per-pose errors."""
    return _slam2d._ate(_trajectory(estimate), _trajectory(ground_truth), align, max_dt_s)


def rpe(estimate, ground_truth, delta=1.0, unit="frames", all_pairs=False, max_dt_s=0.01):
    """Relative pose error (evo_rpe; delta in frames or metres), as `slam2d eval --gt`
    reports it under "rpe"."""
    return _slam2d._rpe(_trajectory(estimate), _trajectory(ground_truth), delta, unit, all_pairs,
                        max_dt_s)
