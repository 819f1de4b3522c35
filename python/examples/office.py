#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The office example from Python: SLAM on the shipped simulated office log, then the
trajectory error against its exact ground truth and the map, written as slam2d run does.

    python3 python/examples/office.py [DATA_DIR [OUTDIR]]

DATA_DIR defaults to data/office beside this file's repository, OUTDIR to out/office-python.
Exits non-zero if the trajectory is off by more than 5 cm RMSE (the office run gives < 1 cm).
"""
import pathlib
import sys
import time

import numpy as np

import slam2d

root = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root / "data" / "office"
out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else root / "out" / "office-python"
out.mkdir(parents=True, exist_ok=True)

start = time.monotonic()
pipeline = slam2d.run(data / "log.clf.gz",
                      progress=lambda n: print(f"\r{n} scans", end="", file=sys.stderr),
                      every=500)
print(file=sys.stderr)
stats = pipeline.stats()
print(f"{stats['scans']} scans, {stats['keyframes']} keyframes, "
      f"{stats['loop_closures']['accepted']} loop closures accepted online and "
      f"{stats['loop_closures']['added_by_refinement']} by refinement "
      f"in {time.monotonic() - start:.1f} s")

trajectory = pipeline.trajectory()  # N x 4: t [s], x [m], y [m], theta [rad]
slam2d.write_tum(out / "trajectory.tum", trajectory)
grid = pipeline.map()  # occupancy: -1 unknown, 0 free .. 100 occupied; row 0 at the smallest y
grid.write(out / "map")
occupied = np.count_nonzero(grid.occupancy >= 65)
print(f"map {grid.width} x {grid.height} cells of {grid.resolution} m, origin {grid.origin}, "
      f"{occupied} occupied cells; written to {out}/map.pgm")

ate = slam2d.ate(trajectory, data / "groundtruth.tum")
rpe = slam2d.rpe(trajectory, data / "groundtruth.tum", delta=1.0, unit="m")
rel = slam2d.relations_metric(trajectory, data / "relations")
print(f"ATE {ate['translation_m']['rmse'] * 100:.2f} cm RMSE over {ate['pairs']} poses, "
      f"{ate['rotation_deg']['rmse']:.3f} deg")
print(f"RPE per metre {rpe['translation_m']['rmse'] * 100:.2f} cm, "
      f"{rpe['rotation_deg']['rmse']:.3f} deg")
print(f"relations: {rel['scored']} scored, {rel['translation_m']['abs']['mean'] * 100:.2f} cm, "
      f"{rel['rotation_deg']['abs']['mean']:.3f} deg mean absolute error")
if ate["translation_m"]["rmse"] > 0.05:
    sys.exit(f"office.py: ATE {ate['translation_m']['rmse']:.3f} m is above 0.05 m")
