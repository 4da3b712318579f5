# SPDX-License-Identifier: GPL-3.0-or-later
"""simplify_dataset(): the CLI's `simplify IN... --out DIR` from Python, the same files."""

import json
import shutil

import pytest

import specsimp
from conftest import data, run_cli


@pytest.fixture
def dataset(tmp_path):
    d = tmp_path / "in"
    d.mkdir()
    for name in ("sphere.obj", "bunny.off"):
        shutil.copy(data(name), d / name)
    (d / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    return d


def test_every_mesh_and_a_failure_stops_no_other(dataset, tmp_path):
    s = specsimp.simplify_dataset(dataset, tmp_path / "out", ratio=0.5, eval_k=20)
    assert (s["ok"], s["missed"], s["failed"]) == (2, 0, 1)
    by_name = {m["input"].rsplit("/", 1)[-1]: m for m in s["meshes"]}
    assert by_name["broken.off"]["status"] == "failed" and by_name["broken.off"]["message"]
    assert not (tmp_path / "out" / "broken.off").exists()
    for name in ("sphere.obj", "bunny.off"):
        m = by_name[name]
        V, F = specsimp.read_mesh(m["mesh"])
        assert V.shape[0] == m["output_vertices"]
        assert specsimp.read_matrix_market(m["P"]).shape == (V.shape[0], m["input_vertices"])
        assert m["metrics"]["k_eval"] == 20
    assert (tmp_path / "out" / "summary.md").read_text().count("\n| ") == 1 + 3  # header, rows
    # Existing outputs are not replaced unasked: those meshes fail, naming the keyword.
    again = specsimp.simplify_dataset([dataset / "sphere.obj"], tmp_path / "out", ratio=0.5)
    assert again["failed"] == 1 and "overwrite=True" in again["meshes"][0]["message"]


def test_same_files_as_the_cli(cli, dataset, tmp_path):
    (dataset / "broken.off").unlink()
    run_cli(cli, "simplify", dataset, "--out", tmp_path / "cli", "--target", 300, "--no-eval",
            "-q", "--format", "ply")
    s = specsimp.simplify_dataset(str(dataset) + "/*", tmp_path / "py", target=300,
                                  evaluate=False, format="ply")
    assert s["ok"] == 2
    for name in ("sphere", "bunny"):
        for ext in ("ply", "mtx"):
            assert (tmp_path / "cli" / f"{name}.{ext}").read_bytes() == \
                (tmp_path / "py" / f"{name}.{ext}").read_bytes()
        a = json.loads((tmp_path / "cli" / f"{name}.json").read_text())
        b = json.loads((tmp_path / "py" / f"{name}.json").read_text())
        assert a["output_vertices"] == b["output_vertices"] == 300


def test_refusals(dataset, tmp_path):
    with pytest.raises(specsimp.ParameterError, match="target or ratio"):
        specsimp.simplify_dataset(dataset, tmp_path / "o")
    with pytest.raises(specsimp.ParameterError, match="format"):
        specsimp.simplify_dataset(dataset, tmp_path / "o", ratio=0.5, format="stl")
    with pytest.raises(specsimp.InputError, match="no file matches"):
        specsimp.simplify_dataset(str(tmp_path / "none*.off"), tmp_path / "o", ratio=0.5)
    with pytest.raises(TypeError, match="no_such"):
        specsimp.simplify_dataset(dataset, tmp_path / "o", ratio=0.5, no_such=1)


def test_the_readers_changes_are_warned_as_the_cli_warns_them(tmp_path):
    n = 8
    V = [(i, j, 0.1 * ((i * j) % 3)) for j in range(n) for i in range(n)]
    Q = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i)
         for j in range(n - 1) for i in range(n - 1)]
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "quads.off").write_text(
        f"OFF\n{len(V)} {len(Q)} 0\n" + "".join("%g %g %g\n" % v for v in V)
        + "".join("4 %d %d %d %d\n" % q for q in Q))
    with pytest.warns(UserWarning, match="triangulated 49 polygons"):
        s = specsimp.simplify_dataset(tmp_path / "in", tmp_path / "out", ratio=0.5,
                                      evaluate=False)
    assert s["meshes"][0]["warnings"] == [
        f"specsimp: warning: {tmp_path / 'in' / 'quads.off'}: triangulated 49 polygons"]
