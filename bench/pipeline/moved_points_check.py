#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Which of the points the dynamic filter left out lay on the simulated world's static walls.
Input: the "moved t=STAMP p=X Y" lines that `SLAM2D_DEBUG_TRACKING=1 slam2d run` prints (STAMP
the scan's ipc timestamp, X Y the point in the robot frame), the world's exact trajectory and
its world file. Each point is placed at the true pose; one within MAX_DIST (default 0.08 m) of a
wall, solid or pillar was static (a false positive); the others are the simulator's people and
spurious returns. Prints both counts and the first static ones.

Usage: SLAM2D_DEBUG_TRACKING=1 slam2d run data/W/log.clf.gz -o OUT 2>&1 >/dev/null | grep '^moved' > M.txt
       moved_points_check.py M.txt data/W/groundtruth.tum data/W/world.txt [MAX_DIST]
"""
import math
import sys

from relations_breakdown import read_tum


def segments_and_pillars(path):
    segs, pillars = [], []
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "pillar":
            pillars.append(tuple(map(float, f[1:4])))
        elif f[0] in ("polygon", "solid"):
            v = list(map(float, f[1:]))
            p = [(v[i], v[i + 1]) for i in range(0, len(v) - 1, 2)]
            segs += [(p[i], p[(i + 1) % len(p)]) for i in range(len(p))]
        elif f[0] in ("wall", "segment"):
            v = list(map(float, f[1:5]))
            segs.append(((v[0], v[1]), (v[2], v[3])))
    return segs, pillars


def distance_to_segment(q, s):
    (ax, ay), (bx, by) = s
    ex, ey = bx - ax, by - ay
    n = ex * ex + ey * ey
    u = max(0.0, min(1.0, ((q[0] - ax) * ex + (q[1] - ay) * ey) / n)) if n > 0 else 0.0
    return math.hypot(ax + u * ex - q[0], ay + u * ey - q[1])


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    truth = {round(t, 3): p for t, p in read_tum(sys.argv[2]).items()}
    segs, pillars = segments_and_pillars(sys.argv[3])
    max_dist = float(sys.argv[4]) if len(sys.argv) > 4 else 0.08
    static, others = [], 0
    for line in open(sys.argv[1]):
        f = line.split()
        if len(f) < 4 or f[0] != "moved":
            continue
        t = round(float(f[1][2:]), 3)
        px, py = float(f[2][2:]), float(f[3])
        x, y, th = truth[t]
        q = (x + math.cos(th) * px - math.sin(th) * py, y + math.sin(th) * px + math.cos(th) * py)
        d = min([distance_to_segment(q, s) for s in segs] +
                [abs(math.hypot(q[0] - c[0], q[1] - c[1]) - c[2]) for c in pillars])
        if d < max_dist:
            static.append((t, q, d))
        else:
            others += 1
    print(f"on static surfaces: {len(static)}; elsewhere (people, spurious returns): {others}")
    for t, q, d in static[:10]:
        print(f"  stamp {t:.3f}: world ({q[0]:.2f}, {q[1]:.2f}), {d:.3f} m from a surface")


if __name__ == "__main__":
    main()
