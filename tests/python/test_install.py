# SPDX-License-Identifier: GPL-3.0-or-later
"""`cmake --install` puts a working module into PREFIX/SPECSIMP_PYTHON_INSTALL_DIR: it
imports from there with nothing of the build tree, and loads the installed libspecsimp."""

import os
import subprocess
import sys
import textwrap

import pytest

CHECK = textwrap.dedent("""
    import specsimp
    V, F = specsimp.read_mesh(__import__("sys").argv[1])
    r = specsimp.simplify(V, F, target=100, evaluate=False)
    libs = [l.split()[-1] for l in open("/proc/self/maps") if "libspecsimp.so" in l]
    print(specsimp.__file__)
    print(libs[0])
    print(r.V.shape[0])
""")


def test_installed_module(tmp_path):
    build = os.environ.get("SPECSIMP_BUILD_DIR")
    pydir = os.environ.get("SPECSIMP_PYTHON_INSTALL_DIR")
    if not build or not pydir:
        pytest.skip("SPECSIMP_BUILD_DIR and SPECSIMP_PYTHON_INSTALL_DIR are not set")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True, timeout=300)
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(prefix / pydir)}
    mesh = os.path.join(os.path.dirname(__file__), "..", "data", "sphere.obj")
    p = subprocess.run([sys.executable, "-c", CHECK, mesh], capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    module, lib, vertices = p.stdout.split()
    assert module.startswith(str(prefix)) and lib.startswith(str(prefix)), p.stdout
    assert vertices == "100"
