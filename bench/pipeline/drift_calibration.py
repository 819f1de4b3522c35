#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Is the keyframe chain's covariance calibrated? For a run with loop closure off
(`slam2d run LOG -o OUT --config NOLOOP.yaml`, NOLOOP.yaml: `loop_closure: {enabled: false}`),
the estimate between two keyframes is the chain of sequential edges between them, and
graph.g2o holds each edge's information. For every ground-truth relation whose two scans lie
`MIN_KF` or more keyframes apart, this propagates the chain's covariance between their
keyframes (right perturbations, as the back end's edge error t2v(Z^-1 Xi^-1 Xj)) and compares
the relation's error with it: the heading error in chain sigmas, and the Mahalanobis^2 of the
whole error (3 dof: mean 3 if calibrated). Printed by chain length: how many times too
confident the chain is, in sigma (the square root of mean Mahalanobis^2 / 3, and the RMS of the
heading z-score). The loop-closure search and gate use this covariance (times
loop_closure.uncertainty_scale) to decide how far to look.

Usage: drift_calibration.py OUTDIR RELATIONS [MIN_KF [A,B,C,E]]
       drift_calibration.py --check   (the propagation against a Monte Carlo of a short chain)
  A,B,C,E: extra noise to try on every edge before propagating, sigma_xy += A + B * distance
  (m), sigma_theta += C + E * |angle| (rad): what a different match-noise model would predict.
"""
import math
import sys

from relations_breakdown import read_relations


def load_tum(path):
    rows = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        f = line.split()
        t, x, y, qz, qw = float(f[0]), float(f[1]), float(f[2]), float(f[6]), float(f[7])
        rows.append((t, (x, y, 2.0 * math.atan2(qz, qw))))
    return rows


def between(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, wrap(b[2] - a[2]))


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(a):
    return between(a, (0.0, 0.0, 0.0))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def inv3(m):
    a, b, c = m[0]
    d, e, f = m[1]
    g, h, i = m[2]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def adjoint(p):
    """SE(2) adjoint of p = (x, y, theta) on (x, y, theta) tangent vectors."""
    c, s = math.cos(p[2]), math.sin(p[2])
    return [[c, -s, p[1]], [s, c, -p[0]], [0.0, 0.0, 1.0]]


EXTRA = None


def chain_covariance(edges, k1, k2):
    """Covariance of the chain k1 -> k2 in k2's frame: the sum of Ad(P^-1) S Ad(P^-1)^T, with P
    the rest of the chain after each edge (edges[j] = (measurement, covariance) into j)."""
    cov = [[0.0] * 3 for _ in range(3)]
    rest = (0.0, 0.0, 0.0)
    for j in range(k2, k1, -1):
        z, s = edges[j]
        ad = adjoint(inverse(rest))
        term = matmul(matmul(ad, s), transpose(ad))
        cov = [[cov[r][c] + term[r][c] for c in range(3)] for r in range(3)]
        rest = compose(z, rest)
    return cov


def check(samples=100000):
    """Three edges perturbed on the right by independent Gaussian noise, composed: the sample
    covariance of the end pose's error against chain_covariance, entry by entry."""
    import random
    rng = random.Random(1)
    z = [(0.5, 0.1, 0.3), (0.4, -0.2, -0.5), (0.7, 0.05, 0.9)]
    var = [(1e-4, 4e-4, 2e-4), (2e-4, 1e-4, 5e-4), (3e-4, 2e-4, 1e-4)]
    edges = {j + 1: (z[j], [[var[j][r] if r == c else 0.0 for c in range(3)] for r in range(3)])
             for j in range(3)}
    predicted = chain_covariance(edges, 0, 3)
    nominal = (0.0, 0.0, 0.0)
    for zj in z:
        nominal = compose(nominal, zj)
    sample = [[0.0] * 3 for _ in range(3)]
    for _ in range(samples):
        p = (0.0, 0.0, 0.0)
        for zj, vj in zip(z, var):
            p = compose(p, compose(zj, tuple(rng.gauss(0.0, math.sqrt(v)) for v in vj)))
        e = between(nominal, p)
        for r in range(3):
            for c in range(3):
                sample[r][c] += e[r] * e[c] / samples
    scale = max(abs(predicted[r][r]) for r in range(3))
    worst = max(abs(predicted[r][c] - sample[r][c]) for r in range(3) for c in range(3)) / scale
    print(f"propagated vs Monte Carlo ({samples} samples): largest difference {100 * worst:.2f} % "
          "of the largest variance")
    return worst < 0.02


def main():
    global EXTRA
    if sys.argv[1:] == ["--check"]:
        sys.exit(0 if check() else 1)
    if len(sys.argv) > 4:
        EXTRA = [float(v) for v in sys.argv[4].split(",")]
    out, relations_path = sys.argv[1], sys.argv[2]
    min_kf = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    edges = {}  # to -> (measurement, covariance) of the sequential edge into it
    for line in open(f"{out}/graph.g2o"):
        f = line.split()
        if not f or f[0] != "EDGE_SE2":
            continue
        i, j = int(f[1]), int(f[2])
        if j != i + 1:
            continue
        z = (float(f[3]), float(f[4]), float(f[5]))
        u = [float(v) for v in f[6:12]]
        info = [[u[0], u[1], u[2]], [u[1], u[3], u[4]], [u[2], u[4], u[5]]]
        cov = inv3(info)
        if EXTRA:
            # Extra edge noise to try: sigma_xy += a + b * distance, sigma_theta += c + e * |angle|.
            a, b, c, e = EXTRA
            d = math.hypot(z[0], z[1])
            cov[0][0] += (a + b * d) ** 2
            cov[1][1] += (a + b * d) ** 2
            cov[2][2] += (c + e * abs(z[2])) ** 2
        edges[j] = (z, cov)
    traj = load_tum(f"{out}/trajectory.tum")
    kfs = load_tum(f"{out}/keyframes.tum")
    # Each scan's keyframe: the latest keyframe at or before it in file order.
    scan_kf, k = [], -1
    for t, _ in traj:
        if k + 1 < len(kfs) and t == kfs[k + 1][0]:
            k += 1
        scan_kf.append(max(k, 0))
    index = {}
    for n, (t, _) in enumerate(traj):
        index.setdefault(t, n)
    bins = [(min_kf, 30), (30, 100), (100, 300), (300, 10**9)]
    acc = {b: [0, 0.0, 0.0, 0.0, 0.0] for b in bins}  # n, sum m2, sum z_th^2, sum err_th^2, sum var_th
    for _, t1, t2, rel_gt in read_relations(relations_path):
        if t1 not in index or t2 not in index:
            continue
        a, b = index[t1], index[t2]
        if a > b:
            a, b = b, a
            rel_gt = inverse(rel_gt)
        k1, k2 = scan_kf[a], scan_kf[b]
        if k2 - k1 < min_kf or any(j not in edges for j in range(k1 + 1, k2 + 1)):
            continue
        cov = chain_covariance(edges, k1, k2)
        rel_est = between(traj[a][1], traj[b][1])
        e = between(rel_gt, rel_est)  # right error, in the second scan's frame
        ci = inv3(cov)
        m2 = sum(e[r] * ci[r][c] * e[c] for r in range(3) for c in range(3))
        for lo, hi in bins:
            if lo <= k2 - k1 < hi:
                st = acc[(lo, hi)]
                st[0] += 1
                st[1] += m2
                st[2] += e[2] ** 2 / cov[2][2]
                st[3] += e[2] ** 2
                st[4] += cov[2][2]
    print("| keyframes apart | relations | over-confidence, sigma (sqrt(mean m2 / 3)) | heading z RMS | heading error RMS deg | chain heading sigma RMS deg |")
    print("|---|---|---|---|---|---|")
    for (lo, hi), (n, m2, z2, e2, v) in acc.items():
        if n == 0:
            continue
        hi_s = "inf" if hi >= 10**9 else str(hi)
        print(f"| {lo}-{hi_s} | {n} | {math.sqrt(m2 / n / 3):.2f} | {math.sqrt(z2 / n):.2f} | "
              f"{math.degrees(math.sqrt(e2 / n)):.3f} | {math.degrees(math.sqrt(v / n)):.3f} |")


if __name__ == "__main__":
    main()
