#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The pipeline benchmark over draws. Loop-closure decisions are knife-edge, so one run of a
# dataset is one sample: this runs Intel, ACES and the shipped simulated datasets with the
# keyframe distance threshold nudged around its default 0.25 m and prints, per dataset, the
# median, mean and worst relations error, rotation error and ATE over the draws.
# Usage: [DRAWS="0.235 0.24 ..." | DRAWS=35] bench/pipeline/draws.sh [SLAM2D_BINARY] [OUTDIR] [EXTRA_CONFIG_YAML]
#   DRAWS: the keyframe thresholds (m); default the set of five 0.245 0.2475 0.25 0.2525 0.255
#   (±2 %); DRAWS=35 runs the seven sets of five bench/RESULTS.md's figures come from.
#   EXTRA_CONFIG_YAML: more config sections to apply to every draw (not `keyframes`).
# Writes OUTDIR/DRAW.yaml and OUTDIR/DRAW/NAME/ (the run's outputs and eval.json). Compare two
# configurations draw by draw with paired.py, beside a change that should change nothing
# (e.g. local_map: {voxel_size: 0.0501}), which loses a large loop now and then too.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
slam2d="${1:-$root/build/tools/slam2d}"
out="${2:-$root/out/draws}"
extra="${3:-}"
shared="${SLAM2D_SHARED_DATA:-$root/../shared/data}"
draws="${DRAWS:-0.245 0.2475 0.25 0.2525 0.255}"
if [ "$draws" = 35 ]; then
  draws="0.245 0.2475 0.25 0.2525 0.255  0.235 0.24 0.2425 0.2575 0.26
    0.23 0.2375 0.2625 0.265 0.27  0.2315 0.2365 0.2415 0.2465 0.2515
    0.2535 0.2585 0.2635 0.2685 0.2735  0.2305 0.2355 0.2405 0.2455 0.2505
    0.2555 0.2605 0.2655 0.2705 0.2755"
fi
mkdir -p "$out"
run() {  # draw name log relations [groundtruth]
  local draw=$1 name=$2 log=$3 rel=$4 gt=${5:-}
  local dir="$out/$draw/$name"
  "$slam2d" run "$log" -o "$dir" --no-map --config "$out/$draw.yaml" > /dev/null
  local args=(--relations "$rel")
  [ -n "$gt" ] && args+=(--gt "$gt")
  "$slam2d" eval "$dir" "${args[@]}" --json > "$dir/eval.json"
}
for draw in $draws; do
  { printf 'keyframes:\n  min_translation: %s\n' "$draw"; [ -n "$extra" ] && cat "$extra"; } \
    > "$out/$draw.yaml"
  run "$draw" intel "$shared/carmen/intel.clf.gz" "$shared/carmen/intel.relations"
  run "$draw" aces "$shared/carmen/aces.clf.gz" "$shared/carmen/aces.relations"
  for ds in office corridor building; do
    run "$draw" "$ds" "$root/data/$ds/log.clf.gz" "$root/data/$ds/relations" \
      "$root/data/$ds/groundtruth.tum"
  done
done
python3 "$root/bench/pipeline/tables.py" draws "$out"
