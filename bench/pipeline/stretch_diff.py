#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How two estimates of the same log differ in their motion over a stretch of it: for each
window of WINDOW seconds in [T0, T1) (seconds from REF's first scan), the relative pose of B
between the window's first and last scan against REF's, as a translation (m) and a heading
(deg) difference. Where a run goes wrong against another (a loop missed, a stretch turned),
this says where; with WINDOW 0 it compares every consecutive pair of scans, and a CARMEN log
as B gives its raw odometry (e.g. a fast spin where odometry is stamped off the laser).

Usage: stretch_diff.py REF.tum B.tum|LOG.clf[.gz] T0 T1 [WINDOW] [MIN_DEG]
  WINDOW: seconds (default T1 - T0: one window); MIN_DEG: print only windows whose heading
  differs by at least this (default 0: all).
"""
import math
import sys

from relations_breakdown import between, read_odometry, read_tum


def main():
    if len(sys.argv) not in (5, 6, 7):
        sys.exit(__doc__)
    ref = read_tum(sys.argv[1])
    b_path = sys.argv[2]
    b = read_tum(b_path) if b_path.endswith(".tum") else read_odometry(b_path)
    t0, t1 = float(sys.argv[3]), float(sys.argv[4])
    window = float(sys.argv[5]) if len(sys.argv) > 5 else t1 - t0
    min_deg = float(sys.argv[6]) if len(sys.argv) > 6 else 0.0
    first = min(ref)
    stamps = [t for t in sorted(ref) if t in b and t0 <= t - first < t1]
    if len(stamps) < 2:
        sys.exit("fewer than two common stamps in the stretch")
    i = 0
    while i < len(stamps) - 1:
        j = i + 1
        while j < len(stamps) - 1 and stamps[j] - stamps[i] < window:
            j += 1
        ra, rb = between(ref[stamps[i]], ref[stamps[j]]), between(b[stamps[i]], b[stamps[j]])
        d = between(ra, rb)
        deg = math.degrees(math.remainder(d[2], 2 * math.pi))
        if abs(deg) >= min_deg:
            print(f"{stamps[i] - first:.2f}-{stamps[j] - first:.2f} s: REF moves "
                  f"{math.hypot(ra[0], ra[1]):.3f} m {math.degrees(math.remainder(ra[2], 2 * math.pi)):+.1f} deg, B differs by "
                  f"{math.hypot(d[0], d[1]):.3f} m {deg:+.1f} deg")
        i = j


if __name__ == "__main__":
    main()
