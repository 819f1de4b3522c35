#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Which relative pose fits a relation's two scans better: the ground truth's, the
trajectory's or raw odometry's. For each relation whose scans are under MAX_DT seconds apart
(default 2), the second scan is placed in the first's frame by each relative pose and scored
by the mean distance of its points (range 0.1-30 m) to the first scan's polyline (consecutive
beams joined where they are closer than 5 cm + 5 % of the range), each distance capped at
0.1 m. A polyline, not the first scan's points: at 1 degree a wall 10 m away is sampled every
17 cm, and point-to-point distances would favour a pose that lines up samples over the true one.

A ground truth made by hand-checked matching on a coarse grid (ACES: 5 cm, 0.25 degrees)
fits its own scans worse than a finer estimate can; where a trajectory fits most relations
better than the ground truth does, its error on them is bounded below by the ground truth's.

Usage: scan_pair_fit.py LOG.clf[.gz] RELATIONS TRAJECTORY.tum [MAX_DT]
"""
import collections
import math
import statistics
import sys

from relations_breakdown import between, error, flaser_records, read_odometry, read_relations, read_tum

CELL = 0.25  # m, bucket of the polyline segments


def read_scans(path):
    """FLASER ipc timestamp -> points in the laser frame, None where a beam has no reading."""
    scans = {}
    for v in flaser_records(path):
        n = int(v[1])
        pts = []
        for i, r in enumerate(float(x) for x in v[2:2 + n]):
            a = -math.pi / 2 + i * math.pi / n  # as slam2d's reader for 180 beams
            pts.append((r * math.cos(a), r * math.sin(a)) if 0.1 < r < 30.0 else None)
        scans[float(v[2 + n + 6])] = pts
    return scans


def polyline_buckets(pts):
    buckets = collections.defaultdict(list)
    for a, b in zip(pts, pts[1:]):
        if a is None or b is None:
            continue
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        if length > 0.05 + 0.05 * math.hypot(*a):
            continue
        for k in range(int(length / 0.1) + 2):
            t = min(1.0, k * 0.1 / max(length, 1e-9))
            x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
            cell = (math.floor(x / CELL), math.floor(y / CELL))
            if not buckets[cell] or buckets[cell][-1] != (a, b):
                buckets[cell].append((a, b))
    return buckets


def segment_distance2(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
    return (a[0] + t * dx - p[0]) ** 2 + (a[1] + t * dy - p[1]) ** 2


def fit(buckets, pts, pose, cap=0.1):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    total, n = 0.0, 0
    for q in pts:
        if q is None:
            continue
        x, y = c * q[0] - s * q[1] + pose[0], s * q[0] + c * q[1] + pose[1]
        i, j = math.floor(x / CELL), math.floor(y / CELL)
        best = cap * cap
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for a, b in buckets.get((i + di, j + dj), ()):
                    best = min(best, segment_distance2((x, y), a, b))
        total += math.sqrt(best)
        n += 1
    return total / max(n, 1)


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    max_dt = float(sys.argv[4]) if len(sys.argv) == 5 else 2.0
    scans = read_scans(sys.argv[1])
    odom = read_odometry(sys.argv[1])
    traj = read_tum(sys.argv[3])
    rows = []
    for n, t1, t2, gt in read_relations(sys.argv[2]):
        if abs(t2 - t1) >= max_dt:
            continue
        if t1 not in traj or t2 not in traj or t1 not in scans or t2 not in scans:
            sys.exit(f"{sys.argv[2]}:{n}: timestamp not in the log and the trajectory")
        est = between(traj[t1], traj[t2])
        buckets = polyline_buckets(scans[t1])
        score = [fit(buckets, scans[t2], p) for p in (gt, est, between(odom[t1], odom[t2]))]
        rows.append((score, error(est, gt)[0]))
    if not rows:
        sys.exit(f"no relation under {max_dt} s")
    print(f"{len(rows)} relations under {max_dt:g} s apart; mean fit of the second scan to the "
          "first's polyline, m (lower is better):")
    print("| relations | ground truth | trajectory | raw odometry | ground truth fits better |")
    print("|---|---|---|---|---|")
    for label, sel in (("all", rows), ("trajectory error > 5 cm", [r for r in rows if r[1] > 0.05])):
        if not sel:
            continue
        m = [statistics.mean(r[0][k] for r in sel) for k in range(3)]
        better = sum(r[0][0] < r[0][1] for r in sel)
        print(f"| {label} ({len(sel)}) | {m[0]:.4f} | {m[1]:.4f} | {m[2]:.4f} | {better}/{len(sel)} |")


if __name__ == "__main__":
    main()
