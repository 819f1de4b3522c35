#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The pipeline benchmark: `slam2d run` on Intel, ACES and the shipped simulated datasets with
# the default parameters, scored with `slam2d eval`. Prints one table row per dataset; the
# loop-closure columns (precision, revisit recall: core/.../loop_closure_quality.h) need ground
# truth, so Intel and ACES show "-". Each run's outputs stay in OUTDIR/NAME.
# Usage: bench/pipeline/run.sh [SLAM2D_BINARY] [OUTDIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
slam2d="${1:-$root/build/tools/slam2d}"
out="${2:-$root/out/bench}"
shared="${SLAM2D_SHARED_DATA:-$root/../shared/data}"
mkdir -p "$out"
row() {  # name log relations [groundtruth]
  local name=$1 log=$2 rel=$3 gt=${4:-}
  "$slam2d" run "$log" -o "$out/$name" --no-map > /dev/null
  local args=(--relations "$rel")
  [ -n "$gt" ] && args+=(--gt "$gt")
  "$slam2d" eval "$out/$name" "${args[@]}" --json > "$out/$name/eval.json"
}
row intel "$shared/carmen/intel.clf.gz" "$shared/carmen/intel.relations"
row aces "$shared/carmen/aces.clf.gz" "$shared/carmen/aces.relations"
for ds in office corridor building; do
  row "$ds" "$root/data/$ds/log.clf.gz" "$root/data/$ds/relations" "$root/data/$ds/groundtruth.tum"
done
python3 "$root/bench/pipeline/tables.py" runs "$out" intel aces office corridor building
