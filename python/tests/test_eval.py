# SPDX-License-Identifier: MIT
"""ATE, RPE and the relations metric from Python: against `slam2d eval --json` on the office
run, and against exact answers on synthetic trajectories."""
import json
import math

import numpy as np
import pytest

import slam2d
from conftest import OFFICE, run_cli


def random_trajectory(n, seed):
    rng = np.random.default_rng(seed)
    steps = rng.normal(scale=[0.3, 0.3, 0.2], size=(n, 3))
    xyz = np.cumsum(steps, axis=0)
    t = 100.0 + 0.1 * np.arange(n)
    return np.column_stack([t, xyz[:, 0], xyz[:, 1], np.angle(np.exp(1j * xyz[:, 2]))])


def transform(traj, x, y, theta):
    """T * P_i for every pose: the whole trajectory moved rigidly."""
    c, s = math.cos(theta), math.sin(theta)
    out = traj.copy()
    out[:, 1] = x + c * traj[:, 1] - s * traj[:, 2]
    out[:, 2] = y + s * traj[:, 1] + c * traj[:, 2]
    out[:, 3] = np.angle(np.exp(1j * (traj[:, 3] + theta)))
    return out


def test_ate_and_rpe_equal_slam2d_eval(office_cli):
    gt = OFFICE / "groundtruth.tum"
    cli = json.loads(run_cli("eval", office_cli, "--gt", gt, "--json"))
    estimate = slam2d.read_tum(office_cli / "trajectory.tum")
    ate = slam2d.ate(estimate, gt)
    assert ate["pairs"] == cli["ate"]["pairs"] == 4020
    for part in ("translation_m", "rotation_deg"):
        for key, value in cli["ate"][part].items():
            assert ate[part][key] == pytest.approx(value, rel=1e-12, abs=1e-15), (part, key)
    assert ate["alignment"] == pytest.approx(cli["ate"]["alignment"], rel=1e-12)
    rpe = slam2d.rpe(office_cli, gt)
    assert rpe["pairs"] == cli["rpe"]["pairs"]
    for part in ("translation_m", "rotation_deg"):
        for key, value in cli["rpe"][part].items():
            assert rpe[part][key] == pytest.approx(value, rel=1e-12, abs=1e-15), (part, key)
    # The per-pose errors are what the statistics summarise.
    e = ate["translation_errors_m"]
    assert math.sqrt(np.mean(e ** 2)) == pytest.approx(ate["translation_m"]["rmse"], rel=1e-12)


def test_relations_metric_equals_slam2d_eval(office_cli):
    rel = OFFICE / "relations"
    cli = json.loads(run_cli("eval", office_cli, "--relations", rel, "--json"))["relations"]
    m = slam2d.relations_metric(office_cli, rel)
    assert (m["count"], m["scored"], m["outside"]) == (cli["count"], cli["scored"], cli["outside"])
    for part in ("translation_m", "rotation_deg"):
        for kind in ("abs", "squared"):
            assert m[part][kind] == pytest.approx(cli[part][kind], rel=1e-12, abs=1e-15)
    assert m["errors"].shape == (m["scored"], 4)
    assert np.mean(m["errors"][:, 2]) == pytest.approx(m["translation_m"]["abs"]["mean"], rel=1e-12)


def test_ate_exact_answers():
    gt = random_trajectory(200, seed=3)
    # A rigid move of the whole trajectory: zero error after alignment, the inverse move found.
    moved = transform(gt, 2.0, -1.0, 0.7)
    ate = slam2d.ate(moved, gt)
    assert ate["translation_m"]["max"] < 1e-9
    assert ate["rotation_deg"]["max"] < 1e-7
    inv_theta = -0.7
    c, s = math.cos(inv_theta), math.sin(inv_theta)
    assert ate["alignment"]["theta"] == pytest.approx(inv_theta, abs=1e-12)
    assert ate["alignment"]["x"] == pytest.approx(-(c * 2.0 - s * -1.0), abs=1e-9)
    assert ate["alignment"]["y"] == pytest.approx(-(s * 2.0 + c * -1.0), abs=1e-9)
    # Without alignment, a known offset per pose is the error.
    offsets = np.random.default_rng(5).normal(scale=0.1, size=(200, 2))
    shifted = gt.copy()
    shifted[:, 1:3] += offsets
    plain = slam2d.ate(shifted, gt, align=False)
    np.testing.assert_allclose(plain["translation_errors_m"],
                               np.hypot(offsets[:, 0], offsets[:, 1]), atol=1e-12)
    assert plain["translation_m"]["rmse"] == pytest.approx(
        math.sqrt(np.mean(np.sum(offsets ** 2, axis=1))), rel=1e-12)


def test_rpe_of_a_rigid_move_is_zero_and_relations_from_itself():
    gt = random_trajectory(100, seed=11)
    rpe = slam2d.rpe(transform(gt, -3.0, 4.0, 2.0), gt, delta=5)
    assert rpe["pairs"] == 19  # i = 0, 5, ..., 95 paired with the next one
    assert rpe["translation_m"]["max"] < 1e-9
    # Relations taken from the trajectory itself score zero.
    i, j = np.arange(0, 90, 3), np.arange(10, 100, 3)
    rel = np.zeros((len(i), 5))
    for k, (a, b) in enumerate(zip(i, j)):
        ca, sa = math.cos(gt[a, 3]), math.sin(gt[a, 3])
        dx, dy = gt[b, 1] - gt[a, 1], gt[b, 2] - gt[a, 2]
        rel[k] = [gt[a, 0], gt[b, 0], ca * dx + sa * dy, -sa * dx + ca * dy,
                  math.remainder(gt[b, 3] - gt[a, 3], 2 * math.pi)]
    m = slam2d.relations_metric(gt, rel)
    assert m["scored"] == len(i)
    assert m["translation_m"]["abs"]["mean"] < 1e-12
    assert m["rotation_deg"]["abs"]["mean"] < 1e-9


def test_bad_input_raises():
    with pytest.raises(ValueError):
        slam2d.ate(np.zeros((3, 3)), np.zeros((3, 4)))
    with pytest.raises(slam2d.Error):
        slam2d.ate(random_trajectory(10, 1), random_trajectory(10, 2) + [50.0, 0, 0, 0])
    with pytest.raises(ValueError):
        slam2d.rpe(random_trajectory(10, 1), random_trajectory(10, 1), unit="km")
