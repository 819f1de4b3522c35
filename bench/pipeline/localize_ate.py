#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""ATE of a `slam2d localize` trajectory in the map's frame.

Usage: localize_ate.py MAP_TRAJ MAP_TRUTH LOC_TRAJ LOC_TRUTH

MAP_TRAJ is the trajectory.tum of the `slam2d run` that made the session, MAP_TRUTH its
ground truth; LOC_TRAJ the localised trajectory.tum, LOC_TRUTH the localised log's ground truth
(both truths in the simulator's world frame).

The map's frame is registered to the world by the map's own trajectory: the SE(2) fit of
MAP_TRAJ to MAP_TRUTH (least squares over every pose, Umeyama without scale). The localised
poses are then scored against LOC_TRUTH brought into the map's frame by that fit, with no fit of
their own: the error a user sees in the map. Printed beside it, for comparison:
  through_start  the map's frame taken as its first pose's truth (no fit at all);
  own_fit        the localised trajectory fitted to its truth (ATE as Sturm et al. 2012 and
                 `slam2d eval --gt` define it).
"""
import math
import sys

from slam2d_data import compose, inverse, read_tum


def matched(est, truth):
    """Pairs (estimate, truth) of the stamps both hold (to 1 us)."""
    keyed = {round(t * 1e6): p for t, p in truth.items()}
    pairs = [(p, keyed[round(t * 1e6)]) for t, p in sorted(est.items())
             if round(t * 1e6) in keyed]
    if not pairs:
        sys.exit("localize_ate.py: no stamp in common between a trajectory and its truth")
    return pairs


def fit(pairs):
    """T (x, y, theta) minimising sum |T * truth - est|^2 over the positions: est ~ T truth."""
    n = len(pairs)
    me = [sum(e[i] for e, _ in pairs) / n for i in (0, 1)]
    mt = [sum(t[i] for _, t in pairs) / n for i in (0, 1)]
    sxx = sxy = 0.0
    for e, t in pairs:
        ax, ay = t[0] - mt[0], t[1] - mt[1]
        bx, by = e[0] - me[0], e[1] - me[1]
        sxx += ax * bx + ay * by
        sxy += ax * by - ay * bx
    th = math.atan2(sxy, sxx)
    c, s = math.cos(th), math.sin(th)
    return (me[0] - (c * mt[0] - s * mt[1]), me[1] - (s * mt[0] + c * mt[1]), th)


def ate(pairs, T):
    sq = 0.0
    for e, t in pairs:
        w = compose(T, t)
        sq += (e[0] - w[0]) ** 2 + (e[1] - w[1]) ** 2
    return math.sqrt(sq / len(pairs))


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    map_pairs = matched(read_tum(sys.argv[1]), read_tum(sys.argv[2]))
    loc_pairs = matched(read_tum(sys.argv[3]), read_tum(sys.argv[4]))
    T_map_world = fit(map_pairs)
    first_est, first_truth = map_pairs[0]
    T_start = compose(first_est, inverse(first_truth))
    print(f"map_frame_ate_m={ate(loc_pairs, T_map_world):.4f} "
          f"through_start_ate_m={ate(loc_pairs, T_start):.4f} "
          f"own_fit_ate_m={ate(loc_pairs, fit(loc_pairs)):.4f} "
          f"map_ate_m={ate(map_pairs, T_map_world):.4f} poses={len(loc_pairs)} "
          f"map_turn_deg={math.degrees(T_map_world[2] - T_start[2]):.3f}")


if __name__ == "__main__":
    main()
