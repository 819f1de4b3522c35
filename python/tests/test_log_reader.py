# SPDX-License-Identifier: MIT
"""slam2d.LogReader against an independent reading of the CARMEN text, and TUM I/O."""
import gzip
import math

import numpy as np
import pytest

import slam2d
from conftest import OFFICE


def flaser_lines():
    with gzip.open(OFFICE / "log.clf.gz", "rt") as f:
        return [line.split() for line in f if line.startswith("FLASER")]


def test_reads_every_scan_with_its_ranges_odometry_and_stamp():
    expected = flaser_lines()
    scans = list(slam2d.LogReader(OFFICE / "log.clf.gz"))
    reader_format = slam2d.LogReader(str(OFFICE / "log.clf.gz")).format
    assert reader_format == "carmen_log"
    assert len(scans) == len(expected) == 4020
    for i in (0, 1, 2000, len(expected) - 1):
        fields, scan = expected[i], scans[i]
        n = int(fields[1])
        assert scan.ranges.dtype == np.float32
        assert scan.ranges.shape == (n,)
        np.testing.assert_array_equal(scan.ranges, np.array(fields[2:2 + n], dtype=np.float32))
        # FLASER n r... x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
        assert scan.odometry == pytest.approx([float(v) for v in fields[5 + n:8 + n]], abs=0)
        assert scan.timestamp == float(fields[8 + n])
        # CARMEN's default FLASER geometry: 180 degrees from -90 (n odd: pi / (n - 1) per beam).
        step = math.pi / (n - 1) if n % 2 else math.pi / n
        assert scan.angle_min == pytest.approx(-math.pi / 2, abs=1e-12)
        assert scan.angle_increment == pytest.approx(step, abs=1e-12)


def test_missing_or_bad_log_raises_naming_the_file(tmp_path):
    with pytest.raises(slam2d.Error, match="nothing-here.clf"):
        list(slam2d.LogReader(tmp_path / "nothing-here.clf"))
    bad = tmp_path / "bad.clf"
    bad.write_text("FLASER 3 1.0 2.0\n")
    with pytest.raises(slam2d.Error, match="bad.clf:1"):
        list(slam2d.LogReader(bad, strict=True))
    reader = slam2d.LogReader(bad)
    assert list(reader) == []
    assert reader.bad_lines == 1


def test_tum_round_trip_and_file_format(tmp_path):
    rng = np.random.default_rng(7)
    traj = np.column_stack([np.arange(5) * 0.1 + 100.0, rng.normal(size=(5, 2)),
                            rng.uniform(-3.0, 3.0, 5)])
    path = tmp_path / "t.tum"
    slam2d.write_tum(path, traj)
    # Independent reading: TUM lines "t x y z qx qy qz qw", yaw = 2 atan2(qz, qw).
    rows = np.loadtxt(path, comments="#")
    np.testing.assert_allclose(rows[:, 0], traj[:, 0], atol=1e-6)
    np.testing.assert_allclose(rows[:, 1:3], traj[:, 1:3], atol=1e-8)
    yaw = 2.0 * np.arctan2(rows[:, 6], rows[:, 7])
    np.testing.assert_allclose(np.angle(np.exp(1j * (yaw - traj[:, 3]))), 0.0, atol=1e-8)
    back = slam2d.read_tum(path)
    np.testing.assert_allclose(back[:, :3], traj[:, :3], atol=1e-6)
    np.testing.assert_allclose(np.angle(np.exp(1j * (back[:, 3] - traj[:, 3]))), 0.0, atol=1e-8)
    with pytest.raises(ValueError):
        slam2d.write_tum(path, np.zeros((3, 3)))
