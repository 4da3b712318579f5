# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared fixtures of the Python module's tests (tests/python/).

    PYTHONPATH=BUILD/python SPECSIMP_CLI=BUILD/specsimp /usr/bin/python3 -m pytest tests/python

ctest runs them so (tests/CMakeLists.txt, python_test); SPECSIMP_BUILD_DIR enables the
installation test.
"""

import os
import subprocess

import numpy as np
import pytest

import specsimp

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")


def data(name):
    return os.path.join(DATA, name)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SPECSIMP_CLI")
    if not path:
        pytest.skip("SPECSIMP_CLI is not set")
    return path


def run_cli(cli, *args):
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p


@pytest.fixture(scope="session")
def bunny():
    return specsimp.read_mesh(data("bunny.off"))


@pytest.fixture(scope="session")
def torus():
    return specsimp.read_mesh(data("tiny_torus.obj"))


@pytest.fixture(scope="session")
def sphere():
    return specsimp.read_mesh(data("sphere.obj"))


def octahedron():
    V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                  [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]], np.int32)
    return V, F
