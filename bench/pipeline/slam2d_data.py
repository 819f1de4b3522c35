# SPDX-License-Identifier: MIT
"""Readers for the files the bench/pipeline tools work on, and the SE(2) arithmetic they share.

- CARMEN logs (.clf / .log, optionally .gz): each FLASER record, its ipc timestamp (the stamp
  `slam2d run` gives the scan's pose) and the odometry pose stored with the scan.
- TUM trajectories (`stamp x y z qx qy qz qw`): planar poses (x, y, theta).
- Relations files (Kuemmerle et al. 2009: `t1 t2 x y z roll pitch yaw`).
- graph.g2o's EDGE_SE2 lines, and the JSON of `slam2d run` (report.json) and
  `slam2d eval --json` (eval.json).

A malformed line ends the program with `FILE:LINE: what is wrong`, as slam2d's own readers do.
Poses are tuples (x, y, theta) in metres and radians.
"""
import gzip
import json
import math
import sys


def fail(path, line, what):
    """Ends the program with a message naming the file and line."""
    sys.exit(f"{path}:{line}: {what}" if line else f"{path}: {what}")


def _floats(path, n, fields):
    try:
        return [float(v) for v in fields]
    except ValueError:
        fail(path, n, f"expected numbers, got '{' '.join(fields)}'")


def _data_lines(path):
    """(line number, fields) of each line that is neither blank nor a '#' comment."""
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                fields = line.split()
                if fields and not fields[0].startswith("#"):
                    yield n, fields
    except OSError as e:
        fail(path, 0, e.strerror)


# --- CARMEN logs ---------------------------------------------------------------------------

def flaser_records(path):
    """(line number, fields) of each FLASER record of a CARMEN log (.gz or plain), in file order.
    fields[0] is 'FLASER', fields[1] the beam count; the record is checked to hold the beams
    and the nine fields after them (x y theta odom_x odom_y odom_theta ipc_timestamp host
    logger_timestamp)."""
    opener = gzip.open if path.endswith(".gz") else open
    try:
        with opener(path, "rt") as f:
            for n, line in enumerate(f, 1):
                fields = line.split()
                if not fields or fields[0] != "FLASER":
                    continue
                if len(fields) < 2 or not fields[1].isdigit():
                    fail(path, n, "FLASER without a beam count")
                if len(fields) < 2 + int(fields[1]) + 7:
                    fail(path, n, f"FLASER with {fields[1]} beams has only {len(fields)} fields")
                yield n, fields
    except (OSError, EOFError) as e:
        fail(path, 0, getattr(e, "strerror", None) or str(e))


def flaser_stamp(path, n, fields):
    """The ipc timestamp of a FLASER record."""
    return _floats(path, n, [fields[2 + int(fields[1]) + 6]])[0]


def read_odometry(path):
    """FLASER ipc timestamp -> the odometry pose (x, y, theta) stored with the scan."""
    odom = {}
    for n, fields in flaser_records(path):
        rest = fields[2 + int(fields[1]):]
        v = _floats(path, n, rest[3:6])
        odom[flaser_stamp(path, n, fields)] = (v[0], v[1], v[2])
    return odom


# --- TUM, relations, g2o -------------------------------------------------------------------

def read_tum_rows(path):
    """(stamp, (x, y, theta)) of each pose of a TUM file, in file order (stamps may repeat)."""
    rows = []
    for n, fields in _data_lines(path):
        if len(fields) != 8:
            fail(path, n, f"expected 8 fields (stamp x y z qx qy qz qw), got {len(fields)}")
        v = _floats(path, n, fields)
        rows.append((v[0], (v[1], v[2], 2.0 * math.atan2(v[6], v[7]))))
    return rows


def read_tum(path):
    """stamp -> (x, y, theta) of a TUM file (a repeated stamp keeps its last pose)."""
    return dict(read_tum_rows(path))


def read_relations(path):
    """(line number, t1, t2, (x, y, theta)) of each relation: the pose of scan t2 in scan t1's
    frame."""
    for n, fields in _data_lines(path):
        if len(fields) != 8:
            fail(path, n, f"expected 8 fields (t1 t2 x y z roll pitch yaw), got {len(fields)}")
        v = _floats(path, n, fields)
        yield n, v[0], v[1], (v[2], v[3], v[7])


def read_g2o_edges(path):
    """(i, j, measurement (x, y, theta), information 3x3) of each EDGE_SE2 of a g2o file."""
    edges = []
    for n, fields in _data_lines(path):
        if fields[0] != "EDGE_SE2":
            continue
        if len(fields) != 12:
            fail(path, n, f"EDGE_SE2 needs 11 values, got {len(fields) - 1}")
        v = _floats(path, n, fields[1:])
        u = v[5:11]
        info = [[u[0], u[1], u[2]], [u[1], u[3], u[4]], [u[2], u[4], u[5]]]
        edges.append((int(v[0]), int(v[1]), (v[2], v[3], v[4]), info))
    return edges


# --- slam2d's JSON -------------------------------------------------------------------------

def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        fail(path, 0, e.strerror)
    except json.JSONDecodeError as e:
        fail(path, e.lineno, e.msg)


def eval_metrics(path):
    """The headline figures of an eval.json: relations translation (m) and rotation (deg)
    means, and the ATE RMSE (m) where the run was scored against a ground truth."""
    e = read_json(path)
    try:
        m = {"relations m": e["relations"]["translation_m"]["abs"]["mean"],
             "rotation deg": e["relations"]["rotation_deg"]["abs"]["mean"]}
    except (KeyError, TypeError):
        fail(path, 0, "no relations.translation_m.abs.mean / rotation_deg.abs.mean")
    ate = e.get("ate", {}).get("translation_m", {}).get("rmse")
    if ate is not None:
        m["ATE m"] = ate
    return m


# --- SE(2) ---------------------------------------------------------------------------------

def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def between(a, b):
    """a^-1 b: pose b in a's frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, b[2] - a[2])


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(a):
    return between(a, (0.0, 0.0, 0.0))


def relation_error(est, rel):
    """Translation (m) and rotation (deg) of E = est rel^-1, the error `slam2d eval` and
    Cartographer's compute_relations_metrics take for one relation."""
    dth = est[2] - rel[2]
    c, s = math.cos(dth), math.sin(dth)
    t = math.hypot(est[0] - (c * rel[0] - s * rel[1]), est[1] - (s * rel[0] + c * rel[1]))
    return t, abs(math.degrees(wrap(dth)))
