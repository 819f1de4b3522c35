#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How a trajectory turns through each spin of a log, against the log's own odometry: the
stretches where odometry turns faster than --rate rad per scan (at least --min-scans scans,
gaps of up to three scans bridged), each with the heading change summed over its scans for
odometry and for the trajectory. A tracking failure in a fast spin shows as a difference far
from the log's usual one (ACES: tracking lost 0.2 rad at t = 718 s in some draws).

Usage: spin_headings.py LOG.clf[.gz] TRAJECTORY.tum [--rate 0.08] [--min-scans 5] [--near T]
  --near T: print only the spin starting nearest to T (s since the first scan)
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from relations_breakdown import read_odometry, read_tum  # noqa: E402


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log")
    ap.add_argument("trajectory")
    ap.add_argument("--rate", type=float, default=0.08, help="rad per scan that counts as spinning")
    ap.add_argument("--min-scans", type=int, default=5)
    ap.add_argument("--near", type=float, default=None)
    a = ap.parse_args()
    odom = read_odometry(a.log)
    traj = read_tum(a.trajectory)
    ts = sorted(odom)
    missing = [t for t in ts if t not in traj]
    if missing:
        sys.exit(f"{a.trajectory}: no pose at {len(missing)} scan stamps of {a.log} (first {missing[0]})")
    fast = [i for i in range(1, len(ts)) if abs(wrap(odom[ts[i]][2] - odom[ts[i - 1]][2])) > a.rate]
    spins = []
    for i in fast:
        if spins and i - spins[-1][-1] <= 3:
            spins[-1].append(i)
        else:
            spins.append([i])
    spins = [s for s in spins if len(s) >= a.min_scans]
    if a.near is not None and spins:
        spins = [min(spins, key=lambda s: abs(ts[s[0] - 1] - ts[0] - a.near))]
    print("| spin, s since the first scan | scans | odometry rad | trajectory rad | trajectory - odometry rad |")
    print("|---|---|---|---|---|")
    for s in spins:
        start = ts[s[0] - 1] - ts[0]
        steps = range(s[0], s[-1] + 1)
        o = sum(wrap(odom[ts[i]][2] - odom[ts[i - 1]][2]) for i in steps)
        t = sum(wrap(traj[ts[i]][2] - traj[ts[i - 1]][2]) for i in steps)
        print(f"| {start:.1f}-{ts[s[-1]] - ts[0]:.1f} | {len(s)} | {o:.3f} | {t:.3f} | {t - o:+.3f} |")


if __name__ == "__main__":
    main()
