"""Fixtures of the Python tests: the module from the build tree, the CLI, the data folders.

Run from the repository root after a build:
    PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
(CTest's Python.pytest does exactly this; DELMESH_CLI names the delmesh program to compare
against, default build/delmesh.)
"""

import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    path = pathlib.Path(os.environ.get("DELMESH_CLI", ROOT / "build" / "delmesh")).resolve()
    if not path.exists():
        pytest.skip(f"the delmesh program is not built ({path})")
    return str(path)


@pytest.fixture(scope="session")
def test_data():
    return ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def shared_data():
    path = ROOT.parent / "shared" / "data"
    if not path.is_dir():
        pytest.skip(f"{path} is absent")
    return path


def unit_cube():
    """The unit cube: 8 points, 6 quads oriented outwards, markers 1..6."""
    points = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float64)
    quads = np.array(
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]],
        dtype=np.int64,
    )
    return points, quads, np.arange(1, 7)


def cube_triangles():
    """The unit cube as 12 triangles."""
    points, quads, _ = unit_cube()
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return points, tris


@pytest.fixture
def cube():
    return unit_cube()
