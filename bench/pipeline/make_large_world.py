#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A large office building for the simulator (sim/include/slam2d/sim/world.h's text format),
and how far a trajectory has drifted when the robot first comes back to where it has been.

`world`: a WIDTH x HEIGHT outline with a ring corridor inside its outer walls, a main corridor
across the middle from the ring's west side to its east side, PARALLEL corridors on each side
of it (the blocks of rooms between them BLOCK_MIN-BLOCK_MAX m deep), and CROSS corridors from
the ring's south side to its north side. Every block of rooms has doors (recesses 0.9-1.2 m
wide, 0.25 m deep) every DOOR_PERIOD +- DOOR_JITTER m (0.5) along each side it turns to a
corridor; a few doors stand open (1-3 m deep); the outer walls have pilasters every 4-9 m.
The tour: the whole ring (the first revisit comes after about 2 (WIDTH + HEIGHT) m), then back through the
main corridor, then out through the first northern parallel corridor and back along the main
corridor the other way. Seeded: the same arguments give the same world.

`drift`: for a simulation directory (from `slam2d simulate`), the first revisit of the ground
truth (a scan within RADIUS m of a scan at least MIN_TRAVEL m of path earlier) and how far
odometry (from the log), or a trajectory (TUM, one pose per scan), is off there: the error of
the relative pose between the two scans, m and degrees.

`near`: the poses of a trajectory whose scans' true positions lie within RADIUS m of the
start, for a map of the corridor there from every pass (a pass not closed to the first one
maps it a second time beside it).

Usage: bench/pipeline/make_large_world.py world SEED [--width 320 --height 210 --corridor 2.5
           --door-period 3.5 --door-jitter 0.5 --parallel 1 --block-min 5 --block-max 10
           --cross 2 --loops 3 --start-at-junction]
           > world.txt
       bench/pipeline/make_large_world.py drift SIM_DIR [TRAJECTORY.tum] [--radius 2]
           [--min-travel 100]
       bench/pipeline/make_large_world.py near SIM_DIR TRAJECTORY.tum [--radius 30] > near.tum"""
import argparse
import gzip
import math
import os
import random
import sys


def door_edge(a, b, period, jitter, rng, max_open_depth, open_fraction, corner_margin):
    """The points of a block edge from a to b (counter-clockwise around the block) with door
    recesses cut into the block (its inside is on the left of a -> b)."""
    (ax, ay), (bx, by) = a, b
    length = math.hypot(bx - ax, by - ay)
    dx, dy = (bx - ax) / length, (by - ay) / length
    nx, ny = -dy, dx
    points = [a]
    s = corner_margin + rng.uniform(0, period)
    while s + 1.2 < length - corner_margin:
        w = rng.uniform(0.9, 1.2)
        depth = 0.25
        if max_open_depth > 1.0 and rng.random() < open_fraction:
            depth = rng.uniform(1.0, max_open_depth)
        p0 = (ax + dx * s, ay + dy * s)
        p1 = (ax + dx * (s + w), ay + dy * (s + w))
        points += [p0, (p0[0] + nx * depth, p0[1] + ny * depth),
                   (p1[0] + nx * depth, p1[1] + ny * depth), p1]
        s += rng.uniform(period - jitter, period + jitter)
    return points


def block(x0, y0, x1, y1, period, jitter, rng):
    """A solid block of rooms with doors on every side."""
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    points = []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        across = (y1 - y0) if i % 2 == 0 else (x1 - x0)  # the block's depth behind this edge
        points += door_edge(a, b, period, jitter, rng, min(3.0, across / 2 - 0.3), 0.08, 3.5)
    return "solid " + " ".join("%.3f %.3f" % p for p in points)


def pilasters(width, height, corridor, rng):
    """Small columns against the outer walls, 0.4 m wide and 0.3 m deep, none in the ring's
    corners (where the robot turns and may swing out)."""
    out = []
    for length, place in [(width, lambda s: (s, 0, s + 0.4, 0.3)),
                          (width, lambda s: (s, height - 0.3, s + 0.4, height)),
                          (height, lambda s: (0, s, 0.3, s + 0.4)),
                          (height, lambda s: (width - 0.3, s, width, s + 0.4))]:
        s = rng.uniform(1, 5)
        while s < length - 1.5:
            if corridor + 1 < s < length - corridor - 1.4:
                out.append("box %.3f %.3f %.3f %.3f" % place(s))
            s += rng.uniform(4, 9)
    return out


def layout(args, rng):
    """Corridor bands: ([(lo, hi)] along y, south to north; index of the main one; [(lo, hi)]
    along x, west to east)."""
    c = args.corridor
    mid = args.height / 2
    rows = [(mid - c / 2, mid + c / 2)]
    for _ in range(args.parallel):  # outwards from the main corridor, both sides
        gap = rng.uniform(args.block_min, args.block_max)
        rows.insert(0, (rows[0][0] - gap - c, rows[0][0] - gap))
        gap = rng.uniform(args.block_min, args.block_max)
        rows.append((rows[-1][1] + gap, rows[-1][1] + gap + c))
    main = args.parallel + 1
    rows = [(0, c)] + rows + [(args.height - c, args.height)]
    cols = [(0, c)]
    for k in range(args.cross):
        x = args.width * (k + 1) / (args.cross + 1) + rng.uniform(-0.1, 0.1) * args.width
        cols.append((x - c / 2, x + c / 2))
    cols.append((args.width - c, args.width))
    return rows, main, cols


def tour(rows, main, cols, loops, at_junction):
    """Waypoints on the corridors' centre lines and the start: see the module docstring."""
    y = [(lo + hi) / 2 for lo, hi in rows]
    x = [(lo + hi) / 2 for lo, hi in cols]
    # Start on the south side of the ring, half way along the block nearest the middle, or
    # where the cross corridor nearest the middle meets it.
    k = min(range(len(cols) - 1), key=lambda i: abs((cols[i][1] + cols[i + 1][0]) / 2 - x[-1] / 2))
    start = ((cols[k][1] + cols[k + 1][0]) / 2, y[0])
    if at_junction and len(cols) > 2:
        start = (min(x[1:-1], key=lambda v: abs(v - x[-1] / 2)), y[0])
    north = main + 1 if main + 1 < len(rows) - 1 else len(rows) - 1
    plan = [
        [(-1, 0), (-1, -1), (0, -1), (0, 0)],                        # the whole ring
        [(-1, 0), (-1, main), (0, main), (0, 0)],                     # back through the main one
        [(-1, 0), (-1, north), (0, north), (0, main), (-1, main), (-1, 0)],  # and the other way
    ]
    points = []
    for loop in plan[:loops]:
        points += [(x[i], y[j]) for i, j in loop] + [start]
    return start, points


def write_world(args):
    rng = random.Random(args.seed)
    rows, main, cols = layout(args, rng)
    print("# slam2d world: units m, headings in degrees")
    print("# written by bench/pipeline/make_large_world.py " + " ".join(sys.argv[1:]))
    print("name large")
    print("polygon 0 0 %g 0 %g %g 0 %g" % (args.width, args.width, args.height, args.height))
    for j in range(len(rows) - 1):
        for i in range(len(cols) - 1):
            print(block(cols[i][1], rows[j][1], cols[i + 1][0], rows[j + 1][0],
                        args.door_period, args.door_jitter, rng))
    for line in pilasters(args.width, args.height, args.corridor, rng):
        print(line)
    start, points = tour(rows, main, cols, args.loops, args.start_at_junction)
    print("start %.3f %.3f 0" % start)
    for p in points:
        print("waypoint %.3f %.3f" % p)


def read_tum(path):
    poses = []
    for line in open(path):
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        poses.append((float(f[1]), float(f[2]), 2 * math.atan2(float(f[6]), float(f[7]))))
    return poses


def read_log_odometry(path):
    poses = []
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        for line in f:
            if line.startswith("ODOM "):
                v = line.split()
                poses.append((float(v[1]), float(v[2]), float(v[3])))
    return poses


def between(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy,
            math.remainder(b[2] - a[2], 2 * math.pi))


def first_revisit(gt, radius, min_travel):
    """(i, k): the first scan k within `radius` of an earlier scan i at least `min_travel` of
    path before it (the nearest such i), or None."""
    cells, path = {}, [0.0]
    for k in range(1, len(gt)):
        path.append(path[-1] + math.hypot(gt[k][0] - gt[k - 1][0], gt[k][1] - gt[k - 1][1]))
    for k, p in enumerate(gt):
        cx, cy = int(p[0] // radius), int(p[1] // radius)
        best = None
        for ddx in (-1, 0, 1):
            for ddy in (-1, 0, 1):
                for i in cells.get((cx + ddx, cy + ddy), ()):
                    d = math.hypot(gt[i][0] - p[0], gt[i][1] - p[1])
                    if path[k] - path[i] >= min_travel and d <= radius and (
                            best is None or d < best[0]):
                        best = (d, i)
        if best is not None:
            return best[1], k, path
        cells.setdefault((cx, cy), []).append(k)
    return None


def drift(args):
    gt = read_tum(args.sim_dir + "/groundtruth.tum")
    if args.trajectory:
        est, what = read_tum(args.trajectory), args.trajectory
    else:
        log = args.sim_dir + "/log.clf"
        est, what = read_log_odometry(log if os.path.exists(log) else log + ".gz"), "odometry"
    if len(est) != len(gt):
        sys.exit("%s: %d poses, the ground truth has %d (one per scan expected)"
                 % (what, len(est), len(gt)))
    hit = first_revisit(gt, args.radius, args.min_travel)
    if hit is None:
        print("no revisit: the ground truth never comes back within %g m" % args.radius)
        return
    i, k, path = hit
    t, e = between(gt[i], gt[k]), between(est[i], est[k])
    err = between(t, e)
    print("first revisit: scan %d (%.0f m driven) comes back to scan %d (%.0f m); %s is off "
          "by %.2f m and %.1f deg there" % (k, path[k], i, path[i], what,
                                            math.hypot(err[0], err[1]), abs(math.degrees(err[2]))))


def near_start(args):
    """The lines of a trajectory (TUM, one pose per scan) whose scan's true position lies
    within `radius` of the start: `slam2d map` of them shows the corridor at the start once,
    or twice where a pass back there was not closed to the first."""
    gt = read_tum(args.sim_dir + "/groundtruth.tum")
    lines = [line for line in open(args.trajectory) if line.split() and line[0] != "#"]
    if len(lines) != len(gt):
        sys.exit("%s: %d poses, the ground truth has %d (one per scan expected)"
                 % (args.trajectory, len(lines), len(gt)))
    x0, y0 = gt[0][0], gt[0][1]
    for g, line in zip(gt, lines):
        if math.hypot(g[0] - x0, g[1] - y0) <= args.radius:
            sys.stdout.write(line)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    w = sub.add_parser("world", help="write a world to stdout")
    w.add_argument("seed", type=int)
    w.add_argument("--width", type=float, default=320.0, help="m (west-east)")
    w.add_argument("--height", type=float, default=210.0, help="m (south-north)")
    w.add_argument("--corridor", type=float, default=2.5, help="corridor width, m")
    w.add_argument("--door-period", type=float, default=3.5, help="m between doors, on average")
    w.add_argument("--door-jitter", type=float, default=0.5,
                   help="m; the distance between doors is uniform in period +- this")
    w.add_argument("--parallel", type=int, default=1, help="parallel corridors each side")
    w.add_argument("--block-min", type=float, default=5.0, help="m between parallel corridors")
    w.add_argument("--block-max", type=float, default=10.0)
    w.add_argument("--cross", type=int, default=2, help="south-north cross corridors")
    w.add_argument("--loops", type=int, default=3, choices=[1, 2, 3], help="loops of the tour")
    w.add_argument("--start-at-junction", action="store_true",
                   help="start where a cross corridor meets the ring, not between two")
    d = sub.add_parser("drift", help="drift at the ground truth's first revisit")
    d.add_argument("sim_dir")
    d.add_argument("trajectory", nargs="?")
    d.add_argument("--radius", type=float, default=2.0, help="m")
    d.add_argument("--min-travel", type=float, default=100.0, help="m of path")
    n = sub.add_parser("near", help="the trajectory's poses near the start (TUM, stdout)")
    n.add_argument("sim_dir")
    n.add_argument("trajectory")
    n.add_argument("--radius", type=float, default=30.0, help="m")
    args = parser.parse_args()
    if args.command == "world":
        if args.corridor < 1.5 or args.block_min < 3 or args.block_max < args.block_min:
            parser.error("need --corridor >= 1.5, --block-min >= 3, --block-max >= --block-min")
        if not 0 <= args.door_jitter < args.door_period - 1.2:
            parser.error("need 0 <= --door-jitter < --door-period - 1.2 (doors are 1.2 m wide "
                         "at most)")
        write_world(args)
    elif args.command == "drift":
        drift(args)
    else:
        near_start(args)


if __name__ == "__main__":
    main()
