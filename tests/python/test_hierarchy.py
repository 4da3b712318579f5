# SPDX-License-Identifier: GPL-3.0-or-later
"""simplify_hierarchy(): every level from one run, P from the input and between levels,
the same levels as the CLI's --levels, and a two-grid solver built from them."""

import json

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import specsimp
from conftest import data, run_cli


def test_levels_and_their_projections(bunny):
    V, F = bunny
    h = specsimp.simplify_hierarchy(V, F, [600, 2000, 1200], eval_k=20)
    assert [l.V.shape[0] for l in h.levels] == [2000, 1200, 600]
    assert [l.target for l in h.levels] == [2000, 1200, 600] and len(h) == 3
    before = V.shape[0]
    for i, l in enumerate(h.levels):
        assert l.reached_target
        assert isinstance(l.P, scipy.sparse.csr_matrix) and l.P.shape == (l.V.shape[0], V.shape[0])
        assert l.P_step.shape == (l.V.shape[0], before)
        assert np.abs(l.P @ np.ones(V.shape[0]) - 1).max() < 1e-12
        previous = h.levels[i - 1].P if i else scipy.sparse.identity(V.shape[0])
        assert abs(l.P_step @ previous - l.P).max() < 1e-12
        assert l.metrics["k_eval"] == 20 and l.metrics["CL"] > 0
        before = l.V.shape[0]
    assert [e["vertices"] for e in h.report["hierarchy"]] == [2000, 1200, 600]
    assert repr(h).endswith("2000 -> 1200 -> 600 vertices)")


def test_fractions_and_refusals(sphere):
    V, F = sphere
    n = V.shape[0]
    h = specsimp.simplify_hierarchy(V, F, [0.5, 0.25], evaluate=False)
    assert [l.V.shape[0] for l in h.levels] == [int(0.5 * n + 0.5), int(0.25 * n + 0.5)]
    assert h.levels[0].metrics is None
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify_hierarchy(V, F, [100, 0.5])
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify_hierarchy(V, F, [])
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify_hierarchy(V, F, [n])
    with pytest.raises(TypeError, match="target"):
        specsimp.simplify_hierarchy(V, F, [100], target=50)
    with pytest.raises(TypeError, match="no_such"):
        specsimp.simplify_hierarchy(V, F, [100], no_such=1)


def test_same_levels_as_the_cli(cli, tmp_path, bunny):
    V, F = bunny
    run_cli(cli, "simplify", data("bunny.off"), "--levels", "2000,700", "-o",
            tmp_path / "b_{n}.off", "--P", tmp_path / "P_{n}.mtx", "--P-step",
            tmp_path / "S_{n}.mtx", "--report", tmp_path / "r.json", "--no-eval", "-q")
    h = specsimp.simplify_hierarchy(V, F, [2000, 700], evaluate=False)
    for l in h.levels:
        Vc, Fc = specsimp.read_mesh(tmp_path / f"b_{l.target}.off")
        assert np.array_equal(Vc, l.V) and np.array_equal(Fc, l.F)
        assert abs(specsimp.read_matrix_market(tmp_path / f"P_{l.target}.mtx") - l.P).max() == 0
        assert abs(specsimp.read_matrix_market(tmp_path / f"S_{l.target}.mtx")
                   - l.P_step).max() == 0
    report = json.loads((tmp_path / "r.json").read_text())
    assert [e["output"] for e in report["hierarchy"]] == [
        str(tmp_path / "b_2000.off"), str(tmp_path / "b_700.off")]


def test_multigrid_from_the_hierarchy(bunny):
    """A multigrid V-cycle for the screened Poisson problem (L + M) x = M f with the
    hierarchy's prolongations and Galerkin coarse matrices converges far faster than its
    smoother alone."""
    V, F = bunny
    h = specsimp.simplify_hierarchy(V, F, [1200, 400], evaluate=False)
    L, M = specsimp.laplacian(V, F)
    A = (L + M).tocsr()
    b = M @ (np.sin(3 * V[:, 0] / np.ptp(V[:, 0])) + V[:, 1] * V[:, 2] / np.ptp(V[:, 1]) ** 2)
    Rs = [h.prolongation(i) for i in range(len(h))]
    assert [R.shape for R in Rs] == [(V.shape[0], 1200), (1200, 400)]
    assert np.abs(Rs[1] @ np.ones(400) - 1).max() < 1e-12
    As = [A]
    for R in Rs:
        As.append((R.T @ As[-1] @ R).tocsr())
    coarsest = scipy.sparse.linalg.factorized(As[-1].tocsc())

    def smooth(A, b, x, sweeps=2):
        D = A.diagonal()
        for _ in range(sweeps):  # damped Jacobi
            x = x + 0.6 * (b - A @ x) / D
        return x

    def v_cycle(level, b, x):
        if level == len(Rs):
            return coarsest(b)
        A, R = As[level], Rs[level]
        x = smooth(A, b, x)
        x = x + R @ v_cycle(level + 1, R.T @ (b - A @ x), np.zeros(R.shape[1]))
        return smooth(A, b, x)

    x = np.zeros_like(b)
    smoothed = np.zeros_like(b)
    for _ in range(15):
        x = v_cycle(0, b, x)
        smoothed = smooth(A, b, smoothed, 4)
    residual = np.linalg.norm(b - A @ x) / np.linalg.norm(b)
    assert residual < 1e-4
    assert residual < 1e-3 * np.linalg.norm(b - A @ smoothed) / np.linalg.norm(b)


def test_attributes_reach_every_level(bunny):
    V, F = bunny
    u = V @ np.array([1.0, -2.0, 0.5]) + 3.0  # linear: carried exactly through each P
    h = specsimp.simplify_hierarchy(V, F, [1500, 500], evaluate=False, attributes={"u": u})
    for l in h.levels:
        assert l.attributes["u"].shape == (l.V.shape[0],)
        assert np.abs(l.attributes["u"] - l.P @ u).max() < 1e-9
