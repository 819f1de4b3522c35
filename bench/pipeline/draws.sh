#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The pipeline benchmark over five draws. Loop-closure decisions are knife-edge, so one run
# of a dataset is one sample: this runs Intel, ACES and the shipped simulated datasets with the
# keyframe distance threshold at 0.245, 0.2475, 0.25, 0.2525 and 0.255 m (±2 % of the default)
# and prints, per dataset, the mean, median and worst relations error and the mean ATE.
# Usage: [DRAWS="0.235 0.24 ..."] bench/pipeline/draws.sh [SLAM2D_BINARY] [OUTDIR] [EXTRA_CONFIG_YAML]
#   EXTRA_CONFIG_YAML: more config sections to apply to every draw (not `keyframes`).
#   DRAWS: other keyframe thresholds (m) instead of the five above (a second, independent set).
#   The sets bench/RESULTS.md uses, 35 draws in all: the default; "0.235 0.24 0.2425 0.2575
#   0.26"; "0.23 0.2375 0.2625 0.265 0.27"; "0.2315 0.2365 0.2415 0.2465 0.2515"; "0.2535
#   0.2585 0.2635 0.2685 0.2735"; "0.2305 0.2355 0.2405 0.2455 0.2505"; "0.2555 0.2605 0.2655
#   0.2705 0.2755". A change that loses a large loop does so in a few draws of
#   35, not in one run: compare two configurations set by set with paired.py, beside a change
#   that should change nothing (e.g. local_map: {voxel_size: 0.0501}), which loses loops too.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
slam2d="${1:-$root/build/tools/slam2d}"
out="${2:-$root/out/draws}"
extra="${3:-}"
shared="${SLAM2D_SHARED_DATA:-$root/../shared/data}"
mkdir -p "$out"
run() {  # draw name log relations [groundtruth]
  local draw=$1 name=$2 log=$3 rel=$4 gt=${5:-}
  local dir="$out/$draw/$name"
  "$slam2d" run "$log" -o "$dir" --no-map --config "$out/$draw.yaml" > /dev/null
  local args=(--relations "$rel")
  [ -n "$gt" ] && args+=(--gt "$gt")
  "$slam2d" eval "$dir" "${args[@]}" --json > "$dir/eval.json"
}
for draw in ${DRAWS:-0.245 0.2475 0.25 0.2525 0.255}; do
  { printf 'keyframes:\n  min_translation: %s\n' "$draw"; [ -n "$extra" ] && cat "$extra"; } \
    > "$out/$draw.yaml"
  run "$draw" intel "$shared/carmen/intel.clf.gz" "$shared/carmen/intel.relations"
  run "$draw" aces "$shared/carmen/aces.clf.gz" "$shared/carmen/aces.relations"
  for ds in office corridor building; do
    run "$draw" "$ds" "$root/data/$ds/log.clf.gz" "$root/data/$ds/relations" \
      "$root/data/$ds/groundtruth.tum"
  done
done
python3 - "$out" <<'PY'
import json, os, statistics, sys
out = sys.argv[1]
draws = sorted(d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d)))
print("| dataset | relations m: mean (median, worst) | rotation °: mean (worst) | ATE m: mean (worst) | per draw, m |")
print("|---|---|---|---|---|")
for name in ["intel", "aces", "office", "corridor", "building"]:
    t, r, a = [], [], []
    for d in draws:
        e = json.load(open(os.path.join(out, d, name, "eval.json")))
        t.append(e["relations"]["translation_m"]["abs"]["mean"])
        r.append(e["relations"]["rotation_deg"]["abs"]["mean"])
        ate = e.get("ate", {}).get("translation_m", {}).get("rmse")
        if ate is not None:
            a.append(ate)
    ate = f"{statistics.mean(a):.3f} ({max(a):.3f})" if a else "-"
    print(f"| {name} | {statistics.mean(t):.4f} ({statistics.median(t):.4f}, {max(t):.4f}) | "
          f"{statistics.mean(r):.3f} ({max(r):.3f}) | {ate} | {', '.join(f'{v:.4f}' for v in t)} |")
PY
