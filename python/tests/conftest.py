# SPDX-License-Identifier: MIT
"""Shared fixtures: the shipped office log, run once by `slam2d run` (the reference the Python
results are compared with) and once from Python."""
import os
import pathlib
import shutil
import subprocess

import pytest

import slam2d

SOURCE_DIR = pathlib.Path(os.environ.get("SLAM2D_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
OFFICE = SOURCE_DIR / "data" / "office"


def slam2d_bin():
    """The slam2d command: $SLAM2D_BIN (set by ctest), else the one on PATH."""
    path = os.environ.get("SLAM2D_BIN") or shutil.which("slam2d")
    if not path:
        pytest.fail("no slam2d command: set SLAM2D_BIN or put slam2d on PATH")
    return path


def run_cli(*args):
    done = subprocess.run([slam2d_bin(), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"slam2d {' '.join(map(str, args))}: {done.stderr}"
    return done.stdout


@pytest.fixture(scope="session")
def office_cli(tmp_path_factory):
    """OUTDIR of `slam2d run data/office/log.clf.gz -o OUTDIR`."""
    out = tmp_path_factory.mktemp("office-cli")
    run_cli("run", OFFICE / "log.clf.gz", "-o", out)
    return out


@pytest.fixture(scope="session")
def office_py():
    """The office log run from Python with the default config."""
    return slam2d.run(OFFICE / "log.clf.gz")
