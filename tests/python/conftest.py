"""Shared fixtures of the Python module's tests: the source tree, the CLI, a temporary folder.

CTest sets PYTHONPATH (the build's python/ folder), SITENAV_CLI and SITENAV_SOURCE_DIR.
"""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(os.environ.get("SITENAV_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
FIG14_MAP = ROOT / "scenarios/paper/maps/fig14_parallel_rotated.grid"
FIG13 = ROOT / "scenarios/paper/fig13_parallel.yaml"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SITENAV_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("SITENAV_CLI (the sitenav executable) not given")
    return path


def run_cli(cli, *args):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=600)
