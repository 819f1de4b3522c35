#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Where a trajectory travels less (or more) than the log's odometry: the log is cut into
windows of WINDOW seconds; in each, the straight-line motion of the trajectory and of odometry
between the window's first and last scan. Prints their totals and ratio over the log, and the
COUNT windows where the trajectory falls shortest of odometry. On a log whose odometry measures
distance well (ACES), a tracking run that loses motion along corridors shows here (the tenth
session's person walking with the robot: 0.63 m short over 5 s at t = 1008 s).

Usage: path_shortfall.py TRAJ.tum LOG.clf[.gz] [WINDOW] [COUNT]   (defaults 5 s, 12)
"""
import math
import sys

from relations_breakdown import between, read_odometry, read_tum


def main():
    if len(sys.argv) not in (3, 4, 5):
        sys.exit(__doc__)
    traj, odom = read_tum(sys.argv[1]), read_odometry(sys.argv[2])
    window = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
    count = int(sys.argv[4]) if len(sys.argv) > 4 else 12
    stamps = sorted(t for t in traj if t in odom)
    if len(stamps) < 2:
        sys.exit("fewer than two stamps common to the trajectory and the log")
    rows, i = [], 0
    while i < len(stamps) - 1:
        j = i
        while j < len(stamps) - 1 and stamps[j] - stamps[i] < window:
            j += 1
        a = between(traj[stamps[i]], traj[stamps[j]])
        b = between(odom[stamps[i]], odom[stamps[j]])
        rows.append((stamps[i] - stamps[0], math.hypot(a[0], a[1]), math.hypot(b[0], b[1])))
        i = j
    total_t, total_o = sum(r[1] for r in rows), sum(r[2] for r in rows)
    print(f"{len(rows)} windows of {window:g} s: trajectory {total_t:.1f} m, odometry "
          f"{total_o:.1f} m, ratio {total_t / total_o:.4f}")
    for t, lt, lo in sorted(rows, key=lambda r: r[1] - r[2])[:count]:
        print(f"t={t:.0f} s: trajectory {lt:.2f} m, odometry {lo:.2f} m, short by {lo - lt:.2f} m")


if __name__ == "__main__":
    main()
