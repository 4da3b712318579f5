# SPDX-License-Identifier: GPL-3.0-or-later
"""The scripts of examples/ run and write their pictures."""

import os
import subprocess
import sys

import pytest

from conftest import HERE, data

EXAMPLES = os.path.join(HERE, "..", "..", "examples")


@pytest.mark.parametrize("script", ["transfer_function.py", "functional_map.py"])
def test_example_writes_a_png(tmp_path, script):
    out = tmp_path / "out.png"
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), data("sphere.obj"),
                        "--target", "200", "--out", str(out)],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_example_runs_from_another_directory(tmp_path):
    """Without a mesh argument the example finds the source tree's bunny itself."""
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, "transfer_function.py"),
                        "--target", "1000"], capture_output=True, text=True, timeout=300,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "transfer.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
