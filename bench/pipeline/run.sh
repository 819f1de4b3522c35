#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The pipeline benchmark: `slam2d run` on Intel, ACES and the shipped simulated datasets with
# the default parameters, scored with `slam2d eval`. Prints one table row per dataset; the
# loop-closure columns (precision, revisit recall: core/.../loop_closure_quality.h) need ground
# truth, so Intel and ACES show "-".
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
  python3 - "$name" "$out/$name" <<'PY'
import json, sys
name, d = sys.argv[1], sys.argv[2]
e = json.load(open(d + "/eval.json")); r = json.load(open(d + "/report.json"))
rel = e["relations"]; t = rel["translation_m"]["abs"]; q = rel["rotation_deg"]["abs"]
ate = e.get("ate", {}).get("translation_m", {}).get("rmse")
lc = r["loop_closures"]
lq = e.get("loop_closures")  # with ground truth only: precision and revisit recall
lcq = (f"{lq['precision']:.3f} | {lq['revisit_recall']:.3f} ({lq['recalled_revisits']}/{lq['revisits']})"
       if lq else "- | -")
print(f"| {name} | {t['mean']:.4f} ± {t['std']:.4f} | {q['mean']:.3f} ± {q['std']:.3f} | "
      f"{'%.3f' % ate if ate is not None else '-'} | {lcq} | {r['scans']} | {r['keyframes']} | "
      f"{lc['accepted']}+{lc['added_by_refinement']} | {r['reoptimizations']['median_ms']:.1f} | "
      f"{r['time_s']['total_wall']:.1f} | {r['real_time_factor']:.0f}x | {r['peak_memory_mb']:.0f} |")
PY
}
echo "| dataset | relations transl. m (mean ± std) | relations rot. deg | ATE RMSE m | loop-closure precision | revisit recall (recalled/revisits) | scans | keyframes | loop closures (online+refined) | re-opt median ms | wall s | real time | peak MB |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
row intel "$shared/carmen/intel.clf.gz" "$shared/carmen/intel.relations"
row aces "$shared/carmen/aces.clf.gz" "$shared/carmen/aces.relations"
for ds in office corridor building; do
  row "$ds" "$root/data/$ds/log.clf.gz" "$root/data/$ds/relations" "$root/data/$ds/groundtruth.tum"
done
