# SPDX-License-Identifier: GPL-3.0-or-later
"""Python results equal the CLI's byte for byte for the same options."""

import json
import os

import numpy as np
import pytest

import specsimp
from conftest import data, run_cli

# Keys of the report that depend on the run (time) or the front end (file names).
VOLATILE = {"seconds", "input", "output"}


def strip(report):
    out = {k: v for k, v in report.items() if k not in VOLATILE}
    out["levels"] = [{k: v for k, v in l.items() if k != "seconds"} for l in report["levels"]]
    return out


@pytest.mark.parametrize("name,target,cli_flags,extra", [
    ("bunny.off", 600, [], {}),
    # Without the evaluation (k = 100 on 11,381 vertices): the report has no metrics then.
    ("camelhead.off", 8000, ["--no-eval"], {"evaluate": False}),
    ("bunny.off", 400, ["--method", "qem", "--k", "10"], {"method": "qem", "k": 10}),
])
def test_simplify_equals_cli(cli, tmp_path, name, target, cli_flags, extra):
    out, p, rep = tmp_path / "cli.off", tmp_path / "cli.mtx", tmp_path / "cli.json"
    args = ["simplify", data(name), "-o", out, "--P", p, "--report", rep, "--target", target,
            "-q", *cli_flags]
    run_cli(cli, *args)

    V, F = specsimp.read_mesh(data(name))
    r = specsimp.simplify(V, F, target=target, **extra)
    specsimp.write_mesh(tmp_path / "py.off", r.V, r.F)
    specsimp.write_matrix_market(tmp_path / "py.mtx", r.P)
    assert (tmp_path / "py.off").read_bytes() == out.read_bytes()
    assert (tmp_path / "py.mtx").read_bytes() == p.read_bytes()
    cli_report = json.loads(rep.read_text())
    assert strip(r.report) == strip(cli_report)
    assert r.report["input"] is None and set(r.report["seconds"]) == set(cli_report["seconds"])
    assert r.P.shape == (r.V.shape[0], V.shape[0])
    assert r.V.dtype == np.float64 and r.F.dtype == np.int32


def test_keep_equals_cli(cli, tmp_path):
    """keep= is --keep FILE: the same outputs, and Result.kept is --keep-out."""
    keep = [5, 400, 17, 5]
    (tmp_path / "keep.txt").write_text("# landmarks\n" + "\n".join(map(str, keep)) + "\n")
    out, p, kept = tmp_path / "cli.off", tmp_path / "cli.mtx", tmp_path / "kept.txt"
    run_cli(cli, "simplify", data("sphere.obj"), "-o", out, "--P", p, "--target", 200,
            "--keep", tmp_path / "keep.txt", "--keep-out", kept, "--no-eval", "-q")
    V, F = specsimp.read_mesh(data("sphere.obj"))
    r = specsimp.simplify(V, F, target=200, keep=keep, evaluate=False)
    specsimp.write_mesh(tmp_path / "py.off", r.V, r.F)
    specsimp.write_matrix_market(tmp_path / "py.mtx", r.P)
    assert (tmp_path / "py.off").read_bytes() == out.read_bytes()
    assert (tmp_path / "py.mtx").read_bytes() == p.read_bytes()
    assert [int(x) for x in kept.read_text().split()] == r.kept.tolist()


def test_evaluate_equals_cli_eval(cli, tmp_path, bunny):
    V, F = bunny
    r = specsimp.simplify(V, F, target=500, evaluate=False)
    specsimp.write_mesh(tmp_path / "c.off", r.V, r.F)
    specsimp.write_matrix_market(tmp_path / "c.mtx", r.P)
    for P, extra in ((r.P, ["--P", tmp_path / "c.mtx"]), (None, [])):
        p = run_cli(cli, "eval", data("bunny.off"), tmp_path / "c.off", "--json", *extra)
        want = json.loads(p.stdout)
        got = specsimp.evaluate(V, F, r.V, r.F, P)
        assert got["C"].shape == (want["k_eval"], want["k_eval"])
        for key in want:
            if key not in ("seconds", "fine", "coarse", "P"):
                assert got[key] == want[key], key
        assert got["P"] == ("given" if P is not None else "closest-point")


def test_keywords_are_the_library_option_table():
    """simplify()'s keywords, their defaults and its documentation come from the table."""
    import inspect
    sig = inspect.signature(specsimp.simplify).parameters
    for o in specsimp.OPTIONS:
        assert o["key"] in sig, o["key"]
        if o["key"] not in ("target", "ratio", "k", "threads"):
            want = o["default"]
            assert sig[o["key"]].default == want, o["key"]
        assert o["key"] in specsimp.simplify.__doc__
    assert sig["method"].default == "fast" and sig["eval_k"].default == 100
    assert sig["evaluate"].default is True
    # keep= is simplify()'s own (a list of vertices), not an option of the table.
    assert sig["keep"].default is None and "keep" not in {o["key"] for o in specsimp.OPTIONS}
    assert "keep" in specsimp.simplify.__doc__
    # The stub lists the same keywords.
    stub = open(os.path.join(os.path.dirname(specsimp.__file__), "__init__.pyi")).read()

    def stub_names(function):
        body = stub[stub.index(f"def {function}("):]
        body = body[:body.index(") ->")]
        return {line.split(":")[0].strip() for line in body.splitlines()[1:] if ":" in line}
    assert stub_names("simplify") == set(sig), sorted(stub_names("simplify") ^ set(sig))
    # simplify_hierarchy(): the same but the levels for target and ratio.
    hsig = inspect.signature(specsimp.simplify_hierarchy).parameters
    assert set(hsig) == set(sig) - {"target", "ratio"} | {"levels"}
    assert list(hsig)[:3] == ["V", "F", "levels"]
    for key in set(hsig) & set(sig):
        assert hsig[key].default == sig[key].default, key
    assert "partitions" in specsimp.simplify_hierarchy.__doc__
    assert stub_names("simplify_hierarchy") == set(hsig), sorted(
        stub_names("simplify_hierarchy") ^ set(hsig))


def test_ratio_equals_target(sphere):
    V, F = sphere
    a = specsimp.simplify(V, F, ratio=0.3, evaluate=False)
    b = specsimp.simplify(V, F, target=a.report["parameters"]["target"], evaluate=False)
    assert np.array_equal(a.V, b.V) and np.array_equal(a.F, b.F)
