#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How noisy a relations file is, from two estimates of the same motion: the reference's and a
trajectory's correction of raw odometry on the short relations (under MAX_DT s apart, default
2; steps of at least 0.1 m by odometry), along the motion and across it.

Both are measurements of one signal, odometry's own error S over the step:
    reference  r = S + Nr        trajectory  t = k S + Nt
with Nr, Nt independent of S and of each other; k is the fraction of odometry's error the
trajectory recovers (1: all of it; below 1 it leans on odometry). Then cov(r, t) = k var(S),
var(r) = var(S) + var(Nr), var(t) = k^2 var(S) + var(Nt), which gives each noise's sigma for a
chosen k (1, 0.85, 0.7 and 0.5). Where the reference is exact (noisy_relations.py with no
noise), the slope of t on r that it prints is k itself. Errors the two share (both are scan
matches of the same scans) raise cov(r, t), so they make var(Nr) come out smaller: the
reference's noise is then a lower bound for that k.

From the reference's noise it prints what a perfect trajectory would score against it on these
relations (the mean of |N(0, diag(sa^2, sc^2))|, the along- and across-track sigmas), as its
contribution to the whole file's mean translational error, and what it would score on the whole
file if the other relations' reference (shorter steps, longer gaps) were as noisy.

Usage: reference_noise.py LOG.clf[.gz] RELATIONS TRAJECTORY.tum [MAX_DT]
"""
import math
import random
import sys

from slam2d_data import between, read_odometry, read_relations, read_tum


def moments(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    va = sum((x - ma) ** 2 for x in a) / n
    vb = sum((y - mb) ** 2 for y in b) / n
    c = sum((x - ma) * (y - mb) for x, y in zip(a, b)) / n
    return va, vb, c


def mean_norm(sa, sc, samples=200000, seed=1):
    rng = random.Random(seed)
    return sum(math.hypot(rng.gauss(0, sa), rng.gauss(0, sc)) for _ in range(samples)) / samples


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    max_dt = float(sys.argv[4]) if len(sys.argv) == 5 else 2.0
    odom = read_odometry(sys.argv[1])
    rels = list(read_relations(sys.argv[2]))
    traj = read_tum(sys.argv[3])
    ref = {"along": [], "across": []}
    est = {"along": [], "across": []}
    for n, t1, t2, gt in rels:
        if abs(t2 - t1) >= max_dt:
            continue
        if t1 not in traj or t2 not in traj or t1 not in odom or t2 not in odom:
            sys.exit(f"{sys.argv[2]}:{n}: timestamp not in the log and the trajectory")
        o, e = between(odom[t1], odom[t2]), between(traj[t1], traj[t2])
        d = math.hypot(o[0], o[1])
        if d < 0.1:
            continue
        u = (o[0] / d, o[1] / d)
        for p, out in ((gt, ref), (e, est)):
            dx, dy = p[0] - o[0], p[1] - o[1]
            out["along"].append(dx * u[0] + dy * u[1])
            out["across"].append(-dx * u[1] + dy * u[0])
    count = len(ref["along"])
    print(f"{count} relations under {max_dt:g} s apart with steps of 0.1 m or more "
          f"(of {len(rels)}); sigmas in m")
    if count < 2:
        sys.exit("too few relations to estimate a noise from")
    m = {axis: moments(ref[axis], est[axis]) for axis in ("along", "across")}  # var r, var t, cov
    print("slope of the trajectory's correction on the reference's (k, where the reference is "
          "exact): " + ", ".join(f"{axis} {c / vr:.3f}" for axis, (vr, _, c) in m.items()))
    print("| k | direction | odometry's error S | reference noise | trajectory noise | correlation r~t |")
    print("|---|---|---|---|---|---|")
    for k in (1.0, 0.85, 0.7, 0.5):
        sig = {}
        for axis, (vr, vt, c) in m.items():
            s = c / k
            nr, nt = max(vr - s, 0.0), max(vt - k * k * s, 0.0)
            sig[axis] = math.sqrt(nr)
            print(f"| {k:g} | {axis} | {math.sqrt(max(s, 0.0)):.4f} | {math.sqrt(nr):.4f} | "
                  f"{math.sqrt(nt):.4f} | {c / math.sqrt(vr * vt):.3f} |")
        per = mean_norm(sig["along"], sig["across"])
        print(f"| {k:g} | a perfect trajectory's contribution to the mean | {per * count / len(rels):.4f} m "
              f"| with the same noise on the other {len(rels) - count} relations: "
              f"{per:.4f} m | | |")


if __name__ == "__main__":
    main()
