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
heading z-score), and how often the search region holds the true relative pose: its position
within 3 sigma of the largest position sigma (the search radius) and its heading within 3 sigma
(the angular window).

Usage: drift_calibration.py OUTDIR RELATIONS [MIN_KF [A,B,C,E | search]]
       drift_calibration.py --check   (the propagation against a Monte Carlo of a short chain)
  A,B,C,E: extra noise on every edge before propagating, an independent error of sigma_xy =
  A + B * distance (m) and sigma_theta = C + E * |angle| (rad): the loop-closure search's drift
  model (LoopClosureOptions drift_translation_floor, drift_translation_rate,
  drift_rotation_floor, drift_rotation_rate). `search` uses the pipeline's defaults of those.
"""
import math
import random
import sys

from slam2d_data import between, compose, inverse, read_g2o_edges, read_relations, read_tum_rows, wrap


# The pipeline's default search drift model (pipeline_config.h, LoopClosureOptions::drift_*).
SEARCH_DRIFT = [0.002, 0.01, 0.001, 0.01]


def inside_search_region(e, cov):
    """Whether error e lies within 3 sigma of the largest position sigma and 3 heading sigmas."""
    tr = cov[0][0] + cov[1][1]
    det = cov[0][0] * cov[1][1] - cov[0][1] ** 2
    largest = 0.5 * tr + math.sqrt(max(0.0, 0.25 * tr * tr - det))
    return math.hypot(e[0], e[1]) <= 3 * math.sqrt(largest) and abs(e[2]) <= 3 * math.sqrt(cov[2][2])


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


def sequential_edges(path, extra):
    """to -> (measurement, covariance) of each sequential edge (j = i + 1) of a graph.g2o, with
    extra = (a, b, c, e) or None: sigma_xy += a + b * distance, sigma_theta += c + e * |angle|."""
    edges = {}
    for i, j, z, info in read_g2o_edges(path):
        if j != i + 1:
            continue
        cov = inv3(info)
        if extra:
            a, b, c, e = extra
            d = math.hypot(z[0], z[1])
            cov[0][0] += (a + b * d) ** 2
            cov[1][1] += (a + b * d) ** 2
            cov[2][2] += (c + e * abs(z[2])) ** 2
        edges[j] = (z, cov)
    return edges


def scan_keyframes(traj, kfs):
    """Each scan's keyframe: the latest keyframe at or before it in file order."""
    scan_kf, k = [], -1
    for t, _ in traj:
        if k + 1 < len(kfs) and t == kfs[k + 1][0]:
            k += 1
        scan_kf.append(max(k, 0))
    return scan_kf


def main():
    if sys.argv[1:] == ["--check"]:
        sys.exit(0 if check() else 1)
    if len(sys.argv) not in (3, 4, 5):
        sys.exit(__doc__)
    out, relations_path = sys.argv[1], sys.argv[2]
    min_kf = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    extra = None
    if len(sys.argv) > 4:
        extra = SEARCH_DRIFT if sys.argv[4] == "search" else [float(v) for v in sys.argv[4].split(",")]
    edges = sequential_edges(f"{out}/graph.g2o", extra)
    traj = read_tum_rows(f"{out}/trajectory.tum")
    scan_kf = scan_keyframes(traj, read_tum_rows(f"{out}/keyframes.tum"))
    index = {}
    for n, (t, _) in enumerate(traj):
        index.setdefault(t, n)
    bins = [(min_kf, 30), (30, 100), (100, 300), (300, 10**9)]
    # n, sum m2, sum z_th^2, sum err_th^2, sum var_th, inside the search region
    acc = {b: [0, 0.0, 0.0, 0.0, 0.0, 0] for b in bins}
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
        e = between(rel_gt, between(traj[a][1], traj[b][1]))  # right error, in the second scan's frame
        e = (e[0], e[1], wrap(e[2]))
        ci = inv3(cov)
        m2 = sum(e[r] * ci[r][c] * e[c] for r in range(3) for c in range(3))
        st = next(acc[(lo, hi)] for lo, hi in bins if lo <= k2 - k1 < hi)
        st[0] += 1
        st[1] += m2
        st[2] += e[2] ** 2 / cov[2][2]
        st[3] += e[2] ** 2
        st[4] += cov[2][2]
        st[5] += inside_search_region(e, cov)
    print("| keyframes apart | relations | over-confidence, sigma (sqrt(mean m2 / 3)) | heading z RMS | heading error RMS deg | chain heading sigma RMS deg | inside the 3-sigma region |")
    print("|---|---|---|---|---|---|---|")
    for (lo, hi), (n, m2, z2, e2, v, inside) in acc.items():
        if n == 0:
            continue
        hi_s = "inf" if hi >= 10**9 else str(hi)
        print(f"| {lo}-{hi_s} | {n} | {math.sqrt(m2 / n / 3):.2f} | {math.sqrt(z2 / n):.2f} | "
              f"{math.degrees(math.sqrt(e2 / n)):.3f} | {math.degrees(math.sqrt(v / n)):.3f} | {inside / n:.3f} |")


if __name__ == "__main__":
    main()
