#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Markdown tables of run.sh, draws.sh and campus.sh, from the runs' report.json and
eval.json (`slam2d eval --json`).

Usage: tables.py runs OUTDIR NAME...        one row per OUTDIR/NAME (run.sh)
       tables.py draws OUTDIR... [--datasets A,B,...]
                                            per dataset, over every OUTDIR/DRAW/NAME/eval.json
                                            (draws.sh; several OUTDIRs pool their draws)
       tables.py campus RUNDIR              the large simulated loop (campus.sh)
"""
import os
import statistics
import sys

from slam2d_data import eval_metrics, fail, read_json

DATASETS = ["intel", "aces", "office", "corridor", "building"]


def runs(out, names):
    print("| dataset | relations transl. m (mean ± std) | relations rot. deg | ATE RMSE m | "
          "loop-closure precision | revisit recall (recalled/revisits) | scans | keyframes | "
          "loop closures (online+refined) | re-opt median ms | wall s | real time | peak MB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        d = os.path.join(out, name)
        e, r = read_json(d + "/eval.json"), read_json(d + "/report.json")
        t = e["relations"]["translation_m"]["abs"]
        q = e["relations"]["rotation_deg"]["abs"]
        ate = e.get("ate", {}).get("translation_m", {}).get("rmse")
        lq = e.get("loop_closures")  # with ground truth only: precision and revisit recall
        lcq = (f"{lq['precision']:.3f} | {lq['revisit_recall']:.3f} "
               f"({lq['recalled_revisits']}/{lq['revisits']})" if lq else "- | -")
        lc = r["loop_closures"]
        print(f"| {name} | {t['mean']:.4f} ± {t['std']:.4f} | {q['mean']:.3f} ± {q['std']:.3f} | "
              f"{'%.3f' % ate if ate is not None else '-'} | {lcq} | {r['scans']} | "
              f"{r['keyframes']} | {lc['accepted']}+{lc['added_by_refinement']} | "
              f"{r['reoptimizations']['median_ms']:.1f} | {r['time_s']['total_wall']:.1f} | "
              f"{rtf(r)} | {r['peak_memory_mb']:.0f} |")


def rtf(report):
    """The real-time factor, "n/a" when the log's stamps give no duration (null)."""
    f = report["real_time_factor"]
    return "n/a" if f is None else f"{f:.0f}x"


def summary(values, digits):
    return (f"{statistics.median(values):.{digits}f} ({statistics.mean(values):.{digits}f}, "
            f"{max(values):.{digits}f})")


def draws(outs, names):
    print("| dataset | runs | relations m: median (mean, worst) | rotation °: median (mean, worst) "
          "| ATE m: median (mean, worst) |")
    print("|---|---|---|---|---|")
    for name in names:
        m = [eval_metrics(os.path.join(out, d, name, "eval.json"))
             for out in outs for d in sorted(os.listdir(out))
             if os.path.isfile(os.path.join(out, d, name, "eval.json"))]
        if not m:
            continue
        ate = [x["ATE m"] for x in m if "ATE m" in x]
        print(f"| {name} | {len(m)} | {summary([x['relations m'] for x in m], 4)} | "
              f"{summary([x['rotation deg'] for x in m], 3)} | "
              f"{summary(ate, 3) if ate else '-'} |")


def campus(d):
    e, r = read_json(d + "/eval.json"), read_json(d + "/report.json")
    t = e["relations"]["translation_m"]["abs"]
    q = e["relations"]["rotation_deg"]["abs"]
    lq, lc = e["loop_closures"], r["loop_closures"]
    print("| dataset | relations m (mean ± std) | rotation ° | ATE RMSE m | loop-closure precision "
          "(incorrect) | keyframe recall | loop closures (online+refined) | wall s | real time |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| campus | {t['mean']:.4f} ± {t['std']:.4f} | {q['mean']:.3f} | "
          f"{e['ate']['translation_m']['rmse']:.3f} | {lq['precision']:.4f} "
          f"({lq['scored'] - lq['correct']}) | {lq['keyframe_recall']:.3f} | "
          f"{lc['accepted']}+{lc['added_by_refinement']} | {r['time_s']['total_wall']:.1f} | "
          f"{rtf(r)} |")


def main():
    args = sys.argv[1:]
    try:
        dispatch(args)
    except KeyError as e:
        sys.exit(f"{args[1]}: a report.json or eval.json under it has no field {e}")


def dispatch(args):
    if len(args) >= 3 and args[0] == "runs":
        runs(args[1], args[2:])
    elif len(args) >= 2 and args[0] == "draws":
        names = DATASETS
        if "--datasets" in args:
            i = args.index("--datasets")
            if i + 1 >= len(args):
                sys.exit(__doc__)
            names = args[i + 1].split(",")
            del args[i:i + 2]
        for out in args[1:]:
            if not os.path.isdir(out):
                fail(out, 0, "not a directory")
        draws(args[1:], names)
    elif len(args) == 2 and args[0] == "campus":
        campus(args[1])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
