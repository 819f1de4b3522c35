# SPDX-License-Identifier: MIT
"""The pipeline from Python against `slam2d run` on the shipped office log: the same
trajectory, keyframes and map, byte for byte where the CLI writes files."""
import json

import numpy as np
import pytest

import slam2d
from conftest import OFFICE


def read_pgm(path):
    """Binary P5 PGM (independent reader): rows top first."""
    data = path.read_bytes()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(data[pos:end])
        pos = end
    assert tokens[0] == b"P5"
    width, height = int(tokens[1]), int(tokens[2])
    pixels = np.frombuffer(data[pos + 1:], dtype=np.uint8)
    return pixels.reshape(height, width)


def test_trajectory_equals_the_cli_one(office_py, office_cli, tmp_path):
    traj = office_py.trajectory()
    assert traj.shape == (4020, 4)
    slam2d.write_tum(tmp_path / "trajectory.tum", traj)
    cli_bytes = (office_cli / "trajectory.tum").read_bytes()
    assert (tmp_path / "trajectory.tum").read_bytes() == cli_bytes
    rows = np.loadtxt(office_cli / "trajectory.tum", comments="#")
    np.testing.assert_allclose(traj[:, 1:3], rows[:, 1:3], atol=1e-8)
    yaw = 2.0 * np.arctan2(rows[:, 6], rows[:, 7])
    np.testing.assert_allclose(np.angle(np.exp(1j * (traj[:, 3] - yaw))), 0.0, atol=1e-8)


def test_keyframes_and_counts_equal_the_cli_report(office_py, office_cli, tmp_path):
    slam2d.write_tum(tmp_path / "keyframes.tum", office_py.keyframes())
    assert (tmp_path / "keyframes.tum").read_bytes() == (office_cli / "keyframes.tum").read_bytes()
    report = json.loads((office_cli / "report.json").read_text())
    stats = office_py.stats()
    assert stats["scans"] == report["scans"] == 4020
    assert stats["keyframes"] == report["keyframes"] == len(office_py.keyframes())
    closures = stats["loop_closures"]
    assert len(office_py.loop_closures()) == closures["accepted"] + closures["added_by_refinement"]
    assert closures["accepted"] > 0
    counts = 0
    for key, value in stats.items():
        for sub_key, sub_value in (value.items() if isinstance(value, dict) else [(None, value)]):
            if isinstance(sub_value, int):  # the counters (times differ from run to run)
                cli = report[key] if sub_key is None else report[key][sub_key]
                assert sub_value == cli, (key, sub_key)
                counts += 1
    assert counts > 20


def test_map_equals_map_pgm(office_py, office_cli):
    m = office_py.map()
    occ = m.occupancy
    assert occ.dtype == np.int8 and occ.shape == (m.height, m.width)
    pgm = read_pgm(office_cli / "map.pgm")
    # map_server's trinary rule with map.yaml's thresholds (0.65, 0.196): rows flipped (PGM top
    # row first, occupancy row 0 at the smallest y).
    expected = np.full(occ.shape, 205, np.uint8)
    expected[(occ >= 0) & (occ <= 20)] = 254
    expected[occ >= 65] = 0
    np.testing.assert_array_equal(expected[::-1], pgm)
    yaml_text = (office_cli / "map.yaml").read_text()
    assert f"resolution: {m.resolution:g}" in yaml_text
    origin_line = next(line for line in yaml_text.splitlines() if line.startswith("origin:"))
    ox, oy, _ = (float(v) for v in origin_line.split("[")[1].split("]")[0].split(","))
    assert (ox, oy) == pytest.approx(m.origin, abs=1e-9)


def test_scans_given_one_by_one_give_the_same_trajectory(office_py):
    p = slam2d.Pipeline()
    for scan in slam2d.LogReader(OFFICE / "log.clf.gz"):
        p.add_scan(scan, keep=False)
    p.finish()
    np.testing.assert_array_equal(p.trajectory(), office_py.trajectory())
    with pytest.raises(slam2d.Error, match="not kept"):
        p.map()
    with pytest.raises(slam2d.Error, match="finished"):
        p.add_scan(slam2d.Scan())


def run_scans(config, scans):
    p = slam2d.Pipeline(config)
    for s in scans:
        p.add_scan(s)
    p.finish()
    return p


def test_config_dict_and_yaml_file_act_alike(tmp_path):
    scans = list(slam2d.LogReader(OFFICE / "log.clf.gz"))[:300]
    config = {"loop_closure": {"enabled": False}, "keyframes": {"min_translation": 0.5}}
    yaml_path = tmp_path / "c.yaml"
    yaml_path.write_text("loop_closure:\n  enabled: false\nkeyframes:\n  min_translation: 0.5\n")
    from_dict, from_yaml = run_scans(config, scans), run_scans(yaml_path, scans)
    assert "min_translation: 0.5" in from_dict.config_yaml()
    np.testing.assert_array_equal(from_dict.trajectory(), from_yaml.trajectory())
    assert from_dict.stats()["loop_closures"]["candidates_verified"] == 0
    # Keyframes twice as far apart: fewer of them than with the defaults (0.25 m).
    assert run_scans(None, scans).stats()["keyframes"] > from_dict.stats()["keyframes"]


def test_bad_config_names_the_key():
    with pytest.raises(slam2d.Error, match=r"config dict:\d+: .*no_such_key"):
        slam2d.Pipeline({"loop_closure": {"no_such_key": 1}})
    with pytest.raises(TypeError):
        slam2d.Pipeline(42)
