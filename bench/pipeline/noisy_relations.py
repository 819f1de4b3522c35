#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A relations file made from an exact ground truth, with Gaussian noise of known sigmas along
and across each step's motion (raw odometry's direction): the check of reference_noise.py on a
simulated world, where it should recover the noise it was given.

One relation from every STRIDE-th scan to the scan STRIDE later (default 3, about 0.5 s at the
worlds' rates, as ACES's short relations); the heading is left exact.

Usage: noisy_relations.py GROUNDTRUTH.tum LOG.clf[.gz] SIGMA_ALONG SIGMA_ACROSS OUT [STRIDE [SEED]]
  e.g. noisy_relations.py data/office/groundtruth.tum data/office/log.clf.gz 0.04 0.015 /tmp/r
       reference_noise.py data/office/log.clf.gz /tmp/r OUT/office/trajectory.tum
"""
import math
import os
import random
import sys

from slam2d_data import between, read_odometry, read_tum


def main():
    if len(sys.argv) not in (6, 7, 8):
        sys.exit(__doc__)
    truth = read_tum(sys.argv[1])
    odom = read_odometry(sys.argv[2])
    sigma_along, sigma_across = float(sys.argv[3]), float(sys.argv[4])
    stride = int(sys.argv[6]) if len(sys.argv) > 6 else 3
    rng = random.Random(int(sys.argv[7]) if len(sys.argv) > 7 else 7)
    stamps = sorted(t for t in truth if t in odom)
    if len(stamps) <= stride:
        sys.exit(f"{sys.argv[1]}: fewer than {stride + 1} poses stamped as the log's scans")
    lines = []
    for i in range(0, len(stamps) - stride, stride):
        t1, t2 = stamps[i], stamps[i + stride]
        r, o = between(truth[t1], truth[t2]), between(odom[t1], odom[t2])
        d = math.hypot(o[0], o[1])
        ux, uy = (o[0] / d, o[1] / d) if d > 1e-9 else (1.0, 0.0)
        a, c = rng.gauss(0.0, sigma_along), rng.gauss(0.0, sigma_across)
        x, y = r[0] + a * ux - c * uy, r[1] + a * uy + c * ux
        lines.append(f"{t1:.6f} {t2:.6f} {x:.6f} {y:.6f} 0 0 0 {r[2]:.6f}\n")
    tmp = sys.argv[5] + ".tmp"
    with open(tmp, "w") as f:
        f.writelines(lines)
    os.replace(tmp, sys.argv[5])
    print(f"{len(lines)} relations written to {sys.argv[5]}")


if __name__ == "__main__":
    main()
