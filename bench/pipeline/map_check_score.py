#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Precision and recall of the map check's regions (report.json's map_consistency) against
the places where the ground truth says the map is doubled.

The truth, without any global alignment of the estimate: two keyframes far apart in time
(GAP s, 30) whose true positions lie within RADIUS m (4) of each other saw the same walls. When
the estimate places them relative to each other differently from the truth (by more than
DISPLACEMENT m, 0.3, at a point LEVER m, 3, in front of the first), the second one's scan is
placed where the estimate puts it relative to the first, and the first at its true pose: when
more than OFF_WALL (20 %) of its endpoints within 10 m then land more than 0.1 m from every
wall of the true raster, the walls it saw are drawn twice (a corridor that slides along
itself is not: its endpoints stay on the true walls). Both keyframes are then "doubled". A
doubled place is a run of at least MIN_RUN (10) doubled keyframes (index steps of at most 7).

- A region is correct when at least half of the keyframes whose beams hit it are doubled.
- A doubled place is found when a region's keyframes (hitting it or seeing through it) include
  one of its keyframes.

Usage: bench/pipeline/map_check_score.py RUN_DIR SIM_DIR [--json]
(SIM_DIR: `slam2d simulate`'s output, or a shipped world's data/NAME: log.clf.gz,
groundtruth.tum, groundtruth_map.yaml)
Prints one line: regions, correct, doubled places, found, and whether the run is broken (has a
doubled place) and flagged (has a region)."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slam2d_data  # noqa: E402

GAP, RADIUS, DISPLACEMENT, LEVER, MIN_RUN, RUN_GAP = 30.0, 4.0, 0.3, 3.0, 10, 7
OFF_WALL, MAX_RANGE, BEAM_STRIDE = 0.2, 10.0, 3


def read_raster(yaml_path):
    """The true raster: (occupied cells as a set of (col, row from the bottom), resolution,
    origin x, origin y)."""
    meta = {}
    for line in open(yaml_path):
        if ":" in line:
            k, v = line.split(":", 1)
            meta[k.strip()] = v.strip()
    res = float(meta["resolution"])
    ox, oy = [float(v) for v in meta["origin"].strip("[]").split(",")[:2]]
    data = open(os.path.join(os.path.dirname(yaml_path), meta["image"]), "rb").read()
    # P5, '#' comment lines, width height, maxval, then the pixels.
    tokens, pos = [], 0
    while len(tokens) < 4:
        end = data.index(b"\n", pos)
        line = data[pos:end].split(b"#")[0]
        tokens += line.split()
        pos = end + 1
    if tokens[0] != b"P5":
        slam2d_data.fail(yaml_path, 0, "the image is not a binary PGM")
    w, h = int(tokens[1]), int(tokens[2])
    pixels = data[pos:pos + w * h]
    occupied = {(c, h - 1 - r) for r in range(h) for c in range(w) if pixels[r * w + c] < 128}
    return occupied, res, ox, oy


def wall_near(raster, x, y):
    occupied, res, ox, oy = raster
    c, r = math.floor((x - ox) / res), math.floor((y - oy) / res)
    return any((c + dc, r + dr) in occupied for dc in range(-2, 3) for dr in range(-2, 3))


def scan_points(fields):
    """Every BEAM_STRIDE-th endpoint within MAX_RANGE of a FLASER record, robot frame (the
    default 180-degree rule of slam2d's reader)."""
    n = int(fields[1])
    inc = math.pi / (n - 1) if n % 2 else math.pi / n
    out = []
    for b in range(0, n, BEAM_STRIDE):
        r = float(fields[2 + b])
        if 0.05 < r < MAX_RANGE:
            a = -math.pi / 2 + b * inc
            out.append((r * math.cos(a), r * math.sin(a)))
    return out


def off_walls(raster, T, points):
    """Fraction of `points` placed at pose T that land off every true wall."""
    if not points:
        return 0.0
    c, s = math.cos(T[2]), math.sin(T[2])
    off = sum(not wall_near(raster, T[0] + c * x - s * y, T[1] + s * x + c * y) for x, y in points)
    return off / len(points)


def doubled_keyframes(est, gt, scans, raster):
    """Indices of the keyframes with a far-in-time neighbour whose walls the estimate draws
    twice (see the module doc)."""
    cell = {}
    for k, (_, p) in enumerate(gt):
        cell.setdefault((math.floor(p[0] / RADIUS), math.floor(p[1] / RADIUS)), []).append(k)
    doubled = set()
    for i, (ti, gi) in enumerate(gt):
        cx, cy = math.floor(gi[0] / RADIUS), math.floor(gi[1] / RADIUS)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cell.get((cx + dx, cy + dy), []):
                    tj, gj = gt[j]
                    if j <= i or abs(tj - ti) < GAP or math.hypot(gj[0] - gi[0], gj[1] - gi[1]) > RADIUS:
                        continue
                    rt, re = slam2d_data.between(gi, gj), slam2d_data.between(est[i][1], est[j][1])
                    err = math.hypot(rt[0] - re[0], rt[1] - re[1]) + LEVER * abs(
                        slam2d_data.wrap(rt[2] - re[2]))
                    if err <= DISPLACEMENT or (i in doubled and j in doubled):
                        continue
                    placed = slam2d_data.compose(gi, re)
                    if off_walls(raster, placed, scans[j]) > OFF_WALL:
                        doubled.update((i, j))
    return doubled


def places(doubled):
    """Runs of doubled keyframes (index steps <= RUN_GAP) with at least MIN_RUN of them."""
    runs = []
    for k in sorted(doubled):
        if runs and k - runs[-1][-1] <= RUN_GAP:
            runs[-1].append(k)
        else:
            runs.append([k])
    return [set(r) for r in runs if len(r) >= MIN_RUN]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("sim")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    est = slam2d_data.read_tum_rows(os.path.join(a.run, "keyframes.tum"))
    gt_path = os.path.join(a.sim, "groundtruth.tum")
    truth = {round(t, 4): p for t, p in slam2d_data.read_tum_rows(gt_path)}
    gt = []
    for t, _ in est:
        if round(t, 4) not in truth:
            slam2d_data.fail(gt_path, 0, f"no pose at the keyframe stamp {t:.6f}")
        gt.append((t, truth[round(t, 4)]))
    log = os.path.join(a.sim, "log.clf.gz")
    by_stamp = {}
    for n, fields in slam2d_data.flaser_records(log):
        by_stamp[round(slam2d_data.flaser_stamp(log, n, fields), 4)] = fields
    scans = [scan_points(by_stamp[round(t, 4)]) for t, _ in est]
    raster = read_raster(os.path.join(a.sim, "groundtruth_map.yaml"))
    report = slam2d_data.read_json(os.path.join(a.run, "report.json"))
    regions = report["map_consistency"]["regions"]
    doubled = doubled_keyframes(est, gt, scans, raster)
    found_places = places(doubled)
    correct = 0
    involved = []
    for r in regions:
        hit = [k["node"] for k in r["keyframes"]]
        correct += 2 * sum(k in doubled for k in hit) >= len(hit)
        involved.append(set(hit) | {k["node"] for k in r["seen_through_by"]})
    found = sum(any(p & s for s in involved) for p in found_places)
    out = dict(regions=len(regions), correct=correct, places=len(found_places), found=found,
               doubled_keyframes=len(doubled), broken=bool(found_places), flagged=bool(regions))
    if a.json:
        print(json.dumps(out))
    else:
        print(" ".join(f"{k} {v}" for k, v in out.items()))


if __name__ == "__main__":
    main()
