#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Peak memory and wall time of `slam2d run` (maps included) on the 450 m x 300 m building of
# make_large_world.py (seed 1, simulated as large_world.sh does) and, when given, on other logs:
# report.json's peak_memory_mb and time_s, and /usr/bin/time -v's maximum resident set size,
# one line per log. The target: at most 200 MB on the building. Not shipped in data/: the
# simulator makes it again, byte-identical for a seed.
# Usage: bench/pipeline/memory.sh SLAM2D_BINARY OUTDIR [LOG ...]
set -euo pipefail
[ $# -ge 2 ] || { sed -n '3,8p' "$0"; exit 2; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
slam2d=$1 out=$2
shift 2
mkdir -p "$out"
sim_args=(--seed 4 --rate 5 --speed 1.0 --accel 1.0 --odom-rot-scale 0.985 --alpha1 0.0002 --alpha2 0.00002)
if [ ! -f "$out/building450/sim/log.clf.gz" ]; then
  mkdir -p "$out/building450"
  "$here/make_large_world.py" world 1 --width 450 --height 300 > "$out/building450/world.txt"
  "$slam2d" simulate --world "$out/building450/world.txt" -o "$out/building450/sim" \
    "${sim_args[@]}" > "$out/building450/simulate.txt"
fi
printf '%-14s %8s %8s %9s %8s %8s %8s\n' log scans peak_MB maxrss_MB wall_s map_s rt_factor
for log in "$out/building450/sim/log.clf.gz" "$@"; do
  name=$(basename "$(dirname "$log")")
  [ "$name" = sim ] && name=building450
  case $log in */carmen/*) name=$(basename "$log" | cut -d. -f1) ;; esac
  run="$out/$name/run"
  /usr/bin/time -v "$slam2d" run "$log" -o "$run" > "$out/$name/run.txt" 2> "$out/$name/time.txt"
  python3 - "$run/report.json" "$out/$name/time.txt" "$name" <<'PY'
import json, re, sys
r = json.load(open(sys.argv[1]))
rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read())
print(f"{sys.argv[3]:<14} {r['scans']:>8} "
      f"{r['peak_memory_mb']:>8.1f} {int(rss.group(1)) / 1024:>9.1f} "
      f"{r['time_s']['total_wall']:>8.2f} {r['time_s']['map']:>8.2f} {r['real_time_factor']:>8.0f}")
PY
done
