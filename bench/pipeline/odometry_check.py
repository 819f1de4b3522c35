#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Two checks of a CARMEN log's odometry against its scans, for deciding how to read a log.

lag LOG TRAJ.tum [LAG ...]: how well odometry's heading steps agree with a trajectory's
  (e.g. `slam2d run`'s) over consecutive scans: the RMS difference, in degrees, for the pose
  each FLASER record carries ("held") and for the ODOM records interpolated at the scan's stamp
  + LAG s (default lags -0.2 ... 0.2). Also how stale the FLASER pose is: the stamp of the ODOM
  record equal to it minus the scan's, median.
change LOG T0 T1: for each scan in [T0, T1) (seconds from the first scan), the median change
  of its readings from the previous scan's (beams below 40 m in both) beside odometry's step:
  a scan that barely changes while odometry moves is a repeated scan or a wheel slip.
"""
import bisect
import gzip
import math
import statistics
import sys

from relations_breakdown import flaser_records, read_tum


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def odom_records(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "ODOM":  # ODOM x y theta tv rv accel ipc_timestamp ...
                yield float(fields[7]), float(fields[1]), float(fields[2]), float(fields[3])


def scans(path):
    """(ipc stamp, ranges, odometry x, y, theta) of each FLASER record, in file order."""
    for f in flaser_records(path):
        n = int(f[1])
        p = 2 + n
        yield (float(f[p + 6]), [float(r) for r in f[2:p]],
               (float(f[p + 3]), float(f[p + 4]), float(f[p + 5])))


def lag(log, traj_path, lags):
    las = list(scans(log))
    odom = list(odom_records(log))
    stamps = [o[0] for o in odom]
    heading = [odom[0][3]]  # unwrapped
    for o in odom[1:]:
        heading.append(heading[-1] + wrap(o[3] - heading[-1]))

    def heading_at(t):
        i = bisect.bisect_right(stamps, t)
        if i <= 0:
            return heading[0]
        if i >= len(stamps):
            return heading[-1]
        span = stamps[i] - stamps[i - 1]
        a = (t - stamps[i - 1]) / span if span > 0 else 0.0
        return heading[i - 1] + a * (heading[i] - heading[i - 1])

    stale = []
    for t, _, (x, y, th) in las:
        i = bisect.bisect_left(stamps, t)
        for j in range(max(0, i - 10), min(len(odom), i + 10)):
            if abs(odom[j][1] - x) + abs(odom[j][2] - y) + abs(wrap(odom[j][3] - th)) < 1e-9:
                stale.append(odom[j][0] - t)
                break
    if stale:
        print(f"FLASER pose = an ODOM record's for {len(stale)} of {len(las)} scans; "
              f"that record's stamp - the scan's: median {statistics.median(stale):+.3f} s")
    traj = read_tum(traj_path)
    pairs = []
    for k in range(1, len(las)):
        t0, t1 = las[k - 1][0], las[k][0]
        if t0 in traj and t1 in traj and 0.0 < t1 - t0 <= 1.0:
            pairs.append((k, t0, t1, wrap(traj[t1][2] - traj[t0][2])))
    held = [(d - wrap(las[k][2][2] - las[k - 1][2][2])) ** 2 for k, _, _, d in pairs]
    print(f"held FLASER pose: {math.degrees(math.sqrt(statistics.mean(held))):.3f} deg RMS "
          f"over {len(pairs)} scan pairs")
    for l in lags:
        sq = [(d - (heading_at(t1 + l) - heading_at(t0 + l))) ** 2 for _, t0, t1, d in pairs]
        print(f"ODOM interpolated at the stamp {l:+.3f} s: "
              f"{math.degrees(math.sqrt(statistics.mean(sq))):.3f} deg RMS")


def change(log, t0, t1):
    first = None
    prev = None
    for t, ranges, odo in scans(log):
        first = t if first is None else first
        if prev is not None and t0 <= t - first < t1:
            d = sorted(abs(a - b) for a, b in zip(ranges, prev[1]) if a < 40.0 and b < 40.0)
            step = math.hypot(odo[0] - prev[2][0], odo[1] - prev[2][1])
            print(f"t={t - first:.3f} median reading change {d[len(d) // 2] if d else float('nan'):.3f} m, "
                  f"odometry step {step:.3f} m {math.degrees(wrap(odo[2] - prev[2][2])):+.2f} deg")
        prev = (t, ranges, odo)


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "lag":
        lags = [float(x) for x in sys.argv[4:]] or [-0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2]
        lag(sys.argv[2], sys.argv[3], lags)
    elif len(sys.argv) == 5 and sys.argv[1] == "change":
        change(sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
