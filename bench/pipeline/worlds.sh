#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The generalisation run: K random buildings from bench/pipeline/make_large_world.py, one per
# seed (FIRST_SEED, FIRST_SEED + 1, ...), each with its own size, corridor width, door period,
# distance between parallel corridors and odometry error, smaller than large_world.sh's so
# that K = 20 run in about 20 minutes on one core. Simulates each, runs `slam2d run` and scores
# it against the exact ground truth and the true occupancy raster. Prints one line per world
# and a summary against the targets: loop-closure precision 1.000 on every world, revisit
# recall >= 0.95, no world with the map's occupied-cell precision below 0.95 (whole map, and
# within 30 m of the start, where the first revisit doubles a corridor it does not close).
# MAP_TOLERANCE=N: occupied cells match the true raster within N cells of 0.05 m (2); the
# whole map is also scored within WALL_TOLERANCE cells (6 = 0.30 m: a map bent by its ATE of
# about 0.1 m passes, a wall drawn twice a corridor's width apart does not).
# Usage: bench/pipeline/worlds.sh SLAM2D_BINARY OUTDIR [K=20] [FIRST_SEED=1] [CONFIG_YAML]
# Writes OUTDIR/SEED/{world.txt,sim/,run/}; a simulation already there is reused.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '3,13p' "$0"; exit 2; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
slam2d=$1 out=$2 k=${3:-20} first=${4:-1} config=${5:-}
# Occupied cells of the map match the true raster within MAP_TOLERANCE cells (0.05 m each;
# 2 = 0.10 m: the few centimetres a right map is off do not count, a doubled wall does).
tol=${MAP_TOLERANCE:-2}
wall_tol=${WALL_TOLERANCE:-6}
args=()
[ -n "$config" ] && args+=(--config "$config")
mkdir -p "$out"
# One world's parameters from its seed: "WORLD_ARGS|SIMULATE_ARGS".
draw() {
  python3 - "$1" <<'PY'
import random, sys
seed = int(sys.argv[1])
r = random.Random(1000003 * seed + 17)
world = "--width %.0f --height %.0f --corridor %.2f --door-period %.2f --block-min %.1f " \
        "--block-max %.1f --cross %d" % (
    r.uniform(110, 180), r.uniform(70, 110), r.uniform(2.2, 3.5), r.uniform(3.0, 6.0),
    r.uniform(5, 7), r.uniform(7, 10), r.choice([1, 2]))
rot = 1 - r.choice([-1, 1]) * r.uniform(0.01, 0.035)
trans = 1 + r.uniform(-0.02, 0.02)
alpha = r.uniform(0.5, 2.0)  # times Probabilistic Robotics' alphas (simulate's defaults)
sim = "--seed %d --rate 5 --speed 1.0 --accel 1.0 --odom-rot-scale %.4f --odom-trans-scale %.4f " \
      "--alpha1 %.5f --alpha2 %.6f --alpha3 %.5f --alpha4 %.6f" % (
    seed, rot, trans, 0.002 * alpha, 0.0005 * alpha, 0.005 * alpha, 0.0005 * alpha)
print(world + "|" + sim)
PY
}
for seed in $(seq "$first" $((first + k - 1))); do
  dir="$out/$seed"
  mkdir -p "$dir"
  if [ ! -f "$dir/sim/log.clf.gz" ]; then
    IFS='|' read -r world_args sim_args <<< "$(draw "$seed")"
    # shellcheck disable=SC2086  # the argument lists are split on purpose
    "$here/make_large_world.py" world "$seed" $world_args > "$dir/world.txt"
    # shellcheck disable=SC2086
    "$slam2d" simulate --world "$dir/world.txt" -o "$dir/sim" $sim_args > "$dir/simulate.txt"
    echo "$world_args | $sim_args" > "$dir/params.txt"
  fi
  "$here/make_large_world.py" drift "$dir/sim" > "$dir/drift.txt"
  "$slam2d" run "$dir/sim/log.clf.gz" -o "$dir/run" --no-map "${args[@]}" > /dev/null
  "$slam2d" eval "$dir/run" --relations "$dir/sim/relations" --gt "$dir/sim/groundtruth.tum" \
    --json > "$dir/run/eval.json"
  "$slam2d" map "$dir/sim/log.clf.gz" "$dir/run/trajectory.tum" \
    --align-to "$dir/sim/groundtruth.tum" -o "$dir/run/map_gt_frame" --no-png > /dev/null
  "$slam2d" eval --map "$dir/run/map_gt_frame.yaml" --map-gt "$dir/sim/groundtruth_map.yaml" \
    --map-tolerance "$tol" --json > "$dir/run/eval_map.json"
  "$slam2d" eval --map "$dir/run/map_gt_frame.yaml" --map-gt "$dir/sim/groundtruth_map.yaml" \
    --map-tolerance "$wall_tol" --json > "$dir/run/eval_map_walls.json"
  "$here/make_large_world.py" near "$dir/sim" "$dir/run/trajectory.tum" > "$dir/run/near_start.tum"
  "$slam2d" map "$dir/sim/log.clf.gz" "$dir/run/near_start.tum" --align-to \
    "$dir/sim/groundtruth.tum" --max-gap 0.1 -o "$dir/run/map_near_start" --no-png > /dev/null 2>&1
  "$slam2d" eval --map "$dir/run/map_near_start.yaml" --map-gt "$dir/sim/groundtruth_map.yaml" \
    --map-tolerance "$tol" --json > "$dir/run/eval_map_near_start.json"
done
python3 - "$out" "$first" "$k" "$tol" "$wall_tol" <<'PY'
import json, re, statistics, sys
out, first, k = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
tol_m, wall_m = 0.05 * int(sys.argv[4]), 0.05 * int(sys.argv[5])
print("| seed | world m | corridor m | door period m | odometry off at first revisit | "
      "relations m | ATE m | precision (incorrect) | revisit recall | occupied precision (whole map "
      f"within {tol_m:.2f} m / within {wall_m:.2f} m / near the start) | wall s |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
rows = []
for seed in range(first, first + k):
    d = "%s/%d" % (out, seed)
    p = open(d + "/params.txt").read()
    val = lambda name: float(re.search(r"--%s (\S+)" % name, p).group(1))
    drift = re.search(r"off by (\S+) m and (\S+) deg", open(d + "/drift.txt").read())
    e = json.load(open(d + "/run/eval.json")); r = json.load(open(d + "/run/report.json"))
    m = json.load(open(d + "/run/eval_map.json"))["map"]; lq = e["loop_closures"]
    ms = json.load(open(d + "/run/eval_map_near_start.json"))["map"]
    mw = json.load(open(d + "/run/eval_map_walls.json"))["map"]
    row = dict(rel=e["relations"]["translation_m"]["abs"]["mean"],
               ate=e["ate"]["translation_m"]["rmse"], prec=lq["precision"],
               wrong=lq["scored"] - lq["correct"], recall=lq["revisit_recall"],
               revisits=lq["revisits"], recalled=lq["recalled_revisits"],
               occ=m["precision"], occ_walls=mw["precision"], occ_start=ms["precision"],
               wall=r["time_s"]["total_wall"])
    rows.append(row)
    print(f"| {seed} | {val('width'):.0f} x {val('height'):.0f} | {val('corridor'):.2f} | "
          f"{val('door-period'):.2f} | "
          f"{drift.group(1) + ' m, ' + drift.group(2) + ' deg' if drift else 'no revisit'} | "
          f"{row['rel']:.4f} | {row['ate']:.3f} | {row['prec']:.4f} ({row['wrong']}) | "
          f"{row['recall']:.3f} | {row['occ']:.4f} / {row['occ_walls']:.4f} / {row['occ_start']:.4f} | "
          f"{row['wall']:.1f} |")
med = lambda key: statistics.median(x[key] for x in rows)
exact = sum(x["prec"] == 1.0 for x in rows)
low_occ = [first + i for i, x in enumerate(rows) if x["occ"] < 0.95]
low_walls = [first + i for i, x in enumerate(rows) if x["occ_walls"] < 0.95]
low_start = [first + i for i, x in enumerate(rows) if x["occ_start"] < 0.95]
revisits = sum(x["revisits"] for x in rows)
recall = sum(x["recalled"] for x in rows) / revisits if revisits else 1.0
print(f"summary over {k} worlds: median relations {med('rel'):.4f} m, median ATE {med('ate'):.3f} m, "
      f"total wall {sum(x['wall'] for x in rows):.0f} s")
print(f"  precision 1.000 on every world: {'yes' if exact == k else 'NO'} ({exact}/{k}; "
      f"{sum(x['wrong'] for x in rows)} incorrect closures in all)")
print(f"  revisit recall >= 0.95: {'yes' if recall >= 0.95 else 'NO'} ({recall:.3f} of "
      f"{revisits} revisits in all; the lowest world's {min(x['recall'] for x in rows):.3f})")
print(f"  occupied precision >= 0.95 on every world: {'yes' if not low_occ else 'NO'} "
      f"(lowest {min(x['occ'] for x in rows):.4f}; below 0.95: {low_occ or 'none'})")
print(f"  ... within {wall_m:.2f} m, where a doubled wall stays: "
      f"{'yes' if not low_walls else 'NO'} (lowest {min(x['occ_walls'] for x in rows):.4f}; "
      f"below 0.95: {low_walls or 'none'})")
print(f"  near the start (within 30 m, the corridor at the first revisit) >= 0.95 on every world: "
      f"{'yes' if not low_start else 'NO'} (lowest {min(x['occ_start'] for x in rows):.4f}; "
      f"below 0.95: {low_start or 'none'})")
PY
