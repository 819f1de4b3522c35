#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Where a relations error comes from: the Kuemmerle et al. relations metric of a trajectory
split by the time between a relation's two scans, next to the same metric for the log's raw
odometry, and how the ground-truth relations differ from odometry (their resolution), with the
error of the short relations grouped by that difference, and the along-track motion of the
trajectory and of odometry against the ground truth's on them (a scale check).

Usage: relations_breakdown.py LOG.clf[.gz] RELATIONS TRAJECTORY.tum [T0 T1 [MIN_S]]
  T0 T1: instead, list each relation with both scans in [T0, T1] (seconds from the log's first
  scan) and at least MIN_S (default 50) apart: the trajectory's and raw odometry's translation
  and heading errors on it (where a stretch of the trajectory went wrong, and whether odometry
  did too).

The error of one relation is the translation of E = (p1^-1 p2) rel^-1, as `slam2d eval` and
Cartographer's compute_relations_metrics define it; the means it prints over all relations
equal `slam2d eval`'s.
"""
import collections
import math
import statistics
import sys

from slam2d_data import between, read_odometry, read_relations, read_tum, relation_error


def list_stretch(odom, traj, relations, t0, t1, min_s):
    """The relations inside [t0, t1] (relative seconds), at least min_s apart."""
    first = min(traj)
    print("| t1 - t2 (s from the first scan) | trajectory m | trajectory deg | raw odometry m | raw odometry deg |")
    print("|---|---|---|---|---|")
    for n, a, b, rel in read_relations(relations):
        if a not in traj or b not in traj or a not in odom or b not in odom:
            sys.exit(f"{relations}:{n}: timestamp not in the log and the trajectory")
        ra, rb = a - first, b - first
        if not (t0 <= min(ra, rb) and max(ra, rb) <= t1 and abs(b - a) >= min_s):
            continue
        e = relation_error(between(traj[a], traj[b]), rel)
        o = relation_error(between(odom[a], odom[b]), rel)
        print(f"| {ra:.1f} - {rb:.1f} | {e[0]:.3f} | {e[1]:.2f} | {o[0]:.3f} | {o[1]:.2f} |")


def main():
    if len(sys.argv) not in (4, 6, 7):
        sys.exit(__doc__)
    odom = read_odometry(sys.argv[1])
    traj = read_tum(sys.argv[3])
    if len(sys.argv) > 4:
        min_s = float(sys.argv[6]) if len(sys.argv) > 6 else 50.0
        list_stretch(odom, traj, sys.argv[2], float(sys.argv[4]), float(sys.argv[5]), min_s)
        return
    rows = []
    for n, t1, t2, rel in read_relations(sys.argv[2]):
        if t1 not in traj or t2 not in traj or t1 not in odom or t2 not in odom:
            sys.exit(f"{sys.argv[2]}:{n}: timestamp not in the log and the trajectory")
        est = between(traj[t1], traj[t2])
        go = between(odom[t1], odom[t2])
        e, o = relation_error(est, rel), relation_error(go, rel)
        rows.append((abs(t2 - t1), e, o, (rel[0] - go[0], rel[1] - go[1]),
                     math.degrees(rel[2] - go[2]), rel[0], est[0], go[0], rel[1], est[1]))
    n = len(rows)
    print(f"{n} relations: trajectory {statistics.mean(r[1][0] for r in rows):.4f} m / "
          f"{statistics.mean(r[1][1] for r in rows):.3f} deg, raw odometry "
          f"{statistics.mean(r[2][0] for r in rows):.4f} m / {statistics.mean(r[2][1] for r in rows):.3f} deg")
    print("| scans apart | relations | trajectory m (median) | its share of the mean m | trajectory deg | raw odometry m |")
    print("|---|---|---|---|---|---|")
    for lo, hi in [(0, 2), (2, 20), (20, 100), (100, math.inf)]:
        sel = [r for r in rows if lo <= r[0] < hi]
        if not sel:
            continue
        print(f"| {lo}-{hi} s | {len(sel)} | {statistics.mean(r[1][0] for r in sel):.4f} "
              f"({statistics.median(r[1][0] for r in sel):.4f}) | {sum(r[1][0] for r in sel) / n:.4f} | "
              f"{statistics.mean(r[1][1] for r in sel):.3f} | {statistics.mean(r[2][0] for r in sel):.4f} |")
    # Ground truth minus odometry on the short relations: a matcher's grid shows as a few
    # exact values (0, one cell, sqrt(2) cells, ...).
    short = [r for r in rows if r[0] < 2]
    d = collections.Counter(round(math.hypot(*r[3]), 3) for r in short)
    print(f"ground truth - odometry on the {len(short)} relations < 2 s apart, most frequent "
          "|translation| (m): " + ", ".join(f"{k:g} x{c}" for k, c in d.most_common(8)))
    h = collections.Counter(round(r[4], 2) for r in short)
    print("... and rotation (deg): " + ", ".join(f"{k:g} x{c}" for k, c in h.most_common(8)))
    # Against a ground truth finer than the estimate's error, the error does not depend on how
    # far the truth lies from odometry (Intel); against one made on a coarse grid it grows with
    # that distance, since a relation whose true correction is below one cell is stored as
    # odometry (error: the estimate's distance from odometry) or as a whole cell away.
    # Scale: the forward motion of the short relations that move at least 0.2 m forward or back.
    moving = [r for r in short if abs(r[5]) >= 0.2]
    if moving:
        truth = sum(abs(r[5]) for r in moving)
        print(f"along-track motion / the ground truth's on the {len(moving)} short relations moving "
              f">= 0.2 m: trajectory {sum(math.copysign(r[6], r[5]) for r in moving) / truth:.4f}, "
              f"raw odometry {sum(math.copysign(r[7], r[5]) for r in moving) / truth:.4f}")
        # A scale error shows in the mean; a spread only in the RMS (signed along the motion).
        along = [(r[6] - r[5]) * math.copysign(1.0, r[5]) for r in moving]
        along_odo = [(r[7] - r[5]) * math.copysign(1.0, r[5]) for r in moving]
        lateral = [r[9] - r[8] for r in moving]
        rms = lambda v: math.sqrt(statistics.mean(x * x for x in v))
        print(f"... their along-track error: trajectory mean {1e3 * statistics.mean(along):+.1f} mm, "
              f"RMS {1e2 * rms(along):.2f} cm; raw odometry mean {1e3 * statistics.mean(along_odo):+.1f} mm, "
              f"RMS {1e2 * rms(along_odo):.2f} cm; the trajectory's lateral error RMS {1e2 * rms(lateral):.2f} cm")
    print("| ground truth - odometry, m (short relations) | relations | trajectory m | raw odometry m |")
    print("|---|---|---|---|")
    groups = collections.defaultdict(list)
    for r in short:
        groups[round(math.hypot(*r[3]), 2)].append(r)
    for g in sorted(groups):
        sel = groups[g]
        if len(sel) < max(5, len(short) // 100):
            continue
        print(f"| {g:.2f} | {len(sel)} | {statistics.mean(r[1][0] for r in sel):.4f} | "
              f"{statistics.mean(r[2][0] for r in sel):.4f} |")


if __name__ == "__main__":
    main()
