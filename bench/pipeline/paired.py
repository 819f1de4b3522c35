#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Two configurations compared run by run: the output directories of two `draws.sh` runs (the
same keyframe thresholds) or of two `seeds.sh` runs (the same seeds), DIR/RUN/DATASET/eval.json.
For each dataset in both, over the runs present in both: the mean, median and worst of each,
the mean of the paired difference B - A with its standard error, and in how many runs B is
better. A difference within about two standard errors is not evidence either way.

Usage: paired.py DIR_A DIR_B [DIR_A2 DIR_B2 ...]   (more pairs pool their runs: several
draw sets, or seed studies of several odometry errors)
"""
import os
import statistics
import sys

from slam2d_data import eval_metrics


def summary(values):
    """Mean (median, worst): a lost loop moves the mean and the worst, not the median."""
    return f"{statistics.mean(values):.4f} ({statistics.median(values):.4f}, {max(values):.4f})"


def main():
    if len(sys.argv) < 3 or len(sys.argv) % 2 != 1:
        sys.exit(__doc__)
    pairs = {}  # dataset -> list of (metrics A, metrics B)
    for a_dir, b_dir in zip(sys.argv[1::2], sys.argv[2::2]):
        runs = sorted(r for r in os.listdir(a_dir) if os.path.isdir(os.path.join(b_dir, r)))
        for run in runs:
            for name in sorted(os.listdir(os.path.join(a_dir, run))):
                pa = os.path.join(a_dir, run, name, "eval.json")
                pb = os.path.join(b_dir, run, name, "eval.json")
                if os.path.isfile(pa) and os.path.isfile(pb):
                    pairs.setdefault(name, []).append((eval_metrics(pa), eval_metrics(pb)))
    if not pairs:
        sys.exit("no RUN/DATASET/eval.json present in both directories of a pair")
    print("| dataset | metric | runs | A: mean (median, worst) | B: mean (median, worst) | B - A (± s.e.) | B better |")
    print("|---|---|---|---|---|---|---|")
    for name, rows in pairs.items():
        for key in rows[0][0]:
            a = [r[0][key] for r in rows]
            b = [r[1][key] for r in rows]
            d = [y - x for x, y in zip(a, b)]
            se = statistics.stdev(d) / len(d) ** 0.5 if len(d) > 1 else float("nan")
            print(f"| {name} | {key} | {len(d)} | {summary(a)} | {summary(b)} | "
                  f"{statistics.mean(d):+.4f} ± {se:.4f} | {sum(x < 0 for x in d)}/{len(d)} |")


if __name__ == "__main__":
    main()
