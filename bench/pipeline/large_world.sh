#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The large-building check: writes the world of bench/pipeline/make_large_world.py with its
# defaults (a 320 m x 210 m building, a 315 m main corridor with doors every 3-4 m, parallel
# corridors 5-10 m from it, the 1 km ring driven first), simulates it with odometry whose
# drift at the first revisit is 22.1 m and 10.9 degrees, runs `slam2d run` on it and scores the
# result against the exact ground truth and the true occupancy raster: relations error, ATE,
# loop-closure precision and revisit recall, the occupied-cell precision of the whole map and of
# the map within 30 m of the start (a corridor mapped twice, side by side, shows there), wall
# time, real-time factor and peak memory. MAP_TOLERANCE=N: cells match within N cells (2).
# Not shipped in data/: the simulator makes it again, byte-identical for a seed.
# Usage: bench/pipeline/large_world.sh SLAM2D_BINARY OUTDIR [CONFIG_YAML]
set -euo pipefail
[ $# -ge 2 ] || { sed -n '3,13p' "$0"; exit 2; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
slam2d=$1 out=$2 config=${3:-}
# The odometry: a 1.5 % rotation scale error and simulate's 1 % distance one (an uncalibrated
# wheel base and radius), rotation noise a tenth (alpha1) and a twenty-fifth (alpha2) of
# simulate's defaults, so that the systematic error dominates: 22.1 m and 10.9 degrees off at
# the first revisit, 1,050 m from the start (make_large_world.py drift prints it).
sim_args=(--seed 4 --rate 5 --speed 1.0 --accel 1.0 --odom-rot-scale 0.985 --alpha1 0.0002 --alpha2 0.00002)
mkdir -p "$out"
if [ ! -f "$out/sim/log.clf.gz" ]; then
  "$here/make_large_world.py" world 1 > "$out/world.txt"
  "$slam2d" simulate --world "$out/world.txt" -o "$out/sim" "${sim_args[@]}" > "$out/simulate.txt"
fi
"$here/make_large_world.py" drift "$out/sim" > "$out/drift.txt"
# Occupied cells of the map match the true raster within MAP_TOLERANCE cells (0.05 m each;
# 2 = 0.10 m: the few centimetres a right map is off do not count, a doubled wall does).
tol=${MAP_TOLERANCE:-2}
args=()
[ -n "$config" ] && args+=(--config "$config")
"$slam2d" run "$out/sim/log.clf.gz" -o "$out/run" --no-map "${args[@]}" > /dev/null
"$slam2d" eval "$out/run" --relations "$out/sim/relations" --gt "$out/sim/groundtruth.tum" --json \
  > "$out/run/eval.json"
# The map in the ground truth's frame, cell by cell against the simulator's raster.
"$slam2d" map "$out/sim/log.clf.gz" "$out/run/trajectory.tum" --align-to "$out/sim/groundtruth.tum" \
  -o "$out/run/map_gt_frame" --no-png > /dev/null
"$slam2d" eval --map "$out/run/map_gt_frame.yaml" --map-gt "$out/sim/groundtruth_map.yaml" \
  --map-tolerance "$tol" --json \
  > "$out/run/eval_map.json"
# The same for the scans within 30 m of the start only, aligned on them: the corridor at the
# first revisit, once or twice. The whole map also counts the bend a loop of a kilometre keeps
# far from its closures even when every closure is right.
"$here/make_large_world.py" near "$out/sim" "$out/run/trajectory.tum" > "$out/run/near_start.tum"
"$slam2d" map "$out/sim/log.clf.gz" "$out/run/near_start.tum" --align-to "$out/sim/groundtruth.tum" \
  --max-gap 0.1 -o "$out/run/map_near_start" --no-png > /dev/null 2>&1
"$slam2d" eval --map "$out/run/map_near_start.yaml" --map-gt "$out/sim/groundtruth_map.yaml" \
  --map-tolerance "$tol" --json > "$out/run/eval_map_near_start.json"
sed -n 1,2p "$out/simulate.txt"
cat "$out/drift.txt"
python3 - "$out/run" <<'PY'
import json, sys
d = sys.argv[1]
e = json.load(open(d + "/eval.json")); r = json.load(open(d + "/report.json"))
m = json.load(open(d + "/eval_map.json"))["map"]
ms = json.load(open(d + "/eval_map_near_start.json"))["map"]
t = e["relations"]["translation_m"]["abs"]; lq = e["loop_closures"]; lc = r["loop_closures"]
print("| world | relations m | ATE RMSE m | loop-closure precision (incorrect) | revisit recall | "
      "occupied precision (whole map / near the start) | loop closures | wall s | real time | peak MB |")
print("|---|---|---|---|---|---|---|---|---|---|")
print(f"| large | {t['mean']:.4f} | {e['ate']['translation_m']['rmse']:.3f} | "
      f"{lq['precision']:.4f} ({lq['scored'] - lq['correct']}) | {lq['revisit_recall']:.3f} | "
      f"{m['precision']:.4f} / {ms['precision']:.4f} | {lc['accepted']}+{lc['added_by_refinement']} | "
      f"{r['time_s']['total_wall']:.1f} | {'n/a' if r['real_time_factor'] is None else '%.0fx' % r['real_time_factor']} | {r['peak_memory_mb']:.0f} |")
PY
