#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Precision and recall of the map check (report.json's map_consistency) against the places the
# ground truth says are doubled (bench/pipeline/map_check_score.py), on the shipped worlds and
# K random buildings of worlds.sh, each run with the defaults and with loop closure off (the
# missed closures double the walls). Prints one line per run and a summary: region precision
# (regions whose keyframes are doubled), place recall (doubled places a region touches), broken
# runs flagged, and default runs not broken that are flagged (none expected), and the check's
# share of the wall time.
# Usage: bench/pipeline/map_check.sh SLAM2D_BINARY OUTDIR [K=4] [FIRST_SEED=1]
# Writes OUTDIR/shipped/NAME/{on,off}, OUTDIR/worlds (worlds.sh's, reused when there) and
# OUTDIR/worlds/SEED/run_off.
set -euo pipefail
[ $# -ge 2 ] || { sed -n '3,12p' "$0"; exit 2; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
slam2d=$1 out=$2 k=${3:-4} first=${4:-1}
mkdir -p "$out/shipped" "$out/worlds"
printf 'loop_closure:\n  enabled: false\n' > "$out/loop_closure_off.yaml"
runs=()  # "NAME|RUN_DIR|SIM_DIR"
for name in office corridor building; do
  for mode in on off; do
    dir="$out/shipped/$name/$mode"
    args=()
    [ "$mode" = off ] && args=(--config "$out/loop_closure_off.yaml")
    "$slam2d" run "$root/data/$name/log.clf.gz" -o "$dir" --no-map "${args[@]}" > /dev/null 2>&1
    runs+=("$name/$mode|$dir|$root/data/$name")
  done
done
missing=0
for seed in $(seq "$first" $((first + k - 1))); do
  [ -f "$out/worlds/$seed/run/report.json" ] || missing=1
done
[ "$missing" = 1 ] && "$here/worlds.sh" "$slam2d" "$out/worlds" "$k" "$first" > "$out/worlds/summary.txt"
for seed in $(seq "$first" $((first + k - 1))); do
  dir="$out/worlds/$seed"
  "$slam2d" run "$dir/sim/log.clf.gz" -o "$dir/run_off" --no-map \
    --config "$out/loop_closure_off.yaml" > /dev/null 2>&1
  runs+=("world $seed/on|$dir/run|$dir/sim" "world $seed/off|$dir/run_off|$dir/sim")
done
for r in "${runs[@]}"; do
  IFS='|' read -r name dir sim <<< "$r"
  echo "$name|$("$here/map_check_score.py" "$dir" "$sim" --json)|$(python3 -c "
import json, sys; t = json.load(open(sys.argv[1]))['time_s']
print(t['map_check'], t['total_wall'])" "$dir/report.json")"
done > "$out/scores.txt"
python3 - "$out/scores.txt" <<'PY'
import json, sys
rows = []
print("| run | regions (correct) | doubled places (found) | broken | flagged | check s / wall s |")
print("|---|---|---|---|---|---|")
for line in open(sys.argv[1]):
    name, score, times = line.rstrip("\n").split("|")
    s = json.loads(score); check, wall = map(float, times.split())
    s.update(name=name, check=check, wall=wall); rows.append(s)
    print(f"| {name} | {s['regions']} ({s['correct']}) | {s['places']} ({s['found']}) | "
          f"{'yes' if s['broken'] else 'no'} | {'yes' if s['flagged'] else 'no'} | "
          f"{check:.3f} / {wall:.1f} |")
regions = sum(r["regions"] for r in rows); correct = sum(r["correct"] for r in rows)
places = sum(r["places"] for r in rows); found = sum(r["found"] for r in rows)
broken = [r for r in rows if r["broken"]]; clean = [r for r in rows if not r["broken"]]
print(f"region precision {correct}/{regions} = {correct / regions if regions else 1:.3f}; "
      f"place recall {found}/{places} = {found / places if places else 1:.3f}")
print(f"broken runs flagged: {sum(r['flagged'] for r in broken)}/{len(broken)}; runs not broken "
      f"but flagged: {sum(r['flagged'] for r in clean)}/{len(clean)}; default runs flagged: "
      f"{sum(r['flagged'] for r in rows if r['name'].endswith('/on'))}/"
      f"{sum(r['name'].endswith('/on') for r in rows)}")
print(f"the check's share of the wall time: {sum(r['check'] for r in rows) / sum(r['wall'] for r in rows):.4f} "
      f"(largest {max(r['check'] / r['wall'] for r in rows):.4f})")
PY
