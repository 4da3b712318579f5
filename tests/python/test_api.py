# SPDX-License-Identifier: GPL-3.0-or-later
"""The functions of the specsimp module: what they return and the properties it has."""

import threading
import warnings

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import specsimp
from conftest import data, octahedron


def test_read_write_roundtrip(tmp_path, bunny):
    V, F = bunny
    assert V.shape == (3485, 3) and V.dtype == np.float64 and F.dtype == np.int32
    for ext in ("off", "obj", "ply"):
        specsimp.write_mesh(tmp_path / f"b.{ext}", V, F)
        V2, F2 = specsimp.read_mesh(tmp_path / f"b.{ext}")
        assert np.array_equal(V, V2) and np.array_equal(F, F2)


def test_read_errors(tmp_path):
    with pytest.raises(specsimp.InputError, match="nothing.off"):
        specsimp.read_mesh(tmp_path / "nothing.off")
    (tmp_path / "bad.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(specsimp.InputError):
        specsimp.read_mesh(tmp_path / "bad.off")
    with pytest.raises(ValueError):  # InputError is a ValueError
        specsimp.write_mesh(tmp_path / "x.xyz", *octahedron())


def test_laplacian_properties(sphere):
    V, F = sphere
    L, M = specsimp.laplacian(V, F)
    assert isinstance(L, scipy.sparse.csr_matrix) and L.shape == (V.shape[0],) * 2
    assert abs(L - L.T).max() < 1e-12
    assert np.abs(L @ np.ones(V.shape[0])).max() < 1e-9
    assert L.diagonal().min() > 0
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1).sum()
    assert M.diagonal().sum() == pytest.approx(1.0, rel=1e-12)  # unit area by default
    assert M.nnz == V.shape[0]
    L_raw, M_raw = specsimp.laplacian(V, F, unit_area=False)
    assert M_raw.diagonal().sum() == pytest.approx(area, rel=1e-12)
    assert abs(L_raw - L).max() < 1e-9 * abs(L).max()  # the cotan weights have no scale


def test_eigs_solve_the_generalized_problem(sphere):
    V, F = sphere
    L, M = specsimp.laplacian(V, F)
    eig = specsimp.eigs(V, F, 10)
    lam, phi = eig
    assert lam.shape == (10,) and phi.shape == (V.shape[0], 10)
    assert np.all(np.diff(lam) >= -1e-9) and abs(lam[0]) < 1e-8
    assert np.abs(phi.T @ (M @ phi) - np.eye(10)).max() < 1e-8
    residual = L @ phi - (M @ phi) * lam
    assert np.abs(residual).max() < 1e-6 * lam[-1]
    # The sphere's first non-zero eigenvalue has multiplicity 3.
    assert lam[1:4] == pytest.approx(np.full(3, lam[2]), rel=1e-3)
    raw = specsimp.eigs(V, F, 10, unit_area=False)
    _, M_raw = specsimp.laplacian(V, F, unit_area=False)
    assert raw.unit_area is False and eig.unit_area is True
    assert lam[1:] == pytest.approx(raw.values[1:] * M_raw.diagonal().sum(), rel=1e-8)
    with pytest.raises(specsimp.ParameterError):
        specsimp.eigs(V, F, V.shape[0])


def test_repair_reports_what_it_did():
    V, F = octahedron()
    F2 = np.vstack([F, F[:1], [[0, 0, 1]]])          # a duplicate and a degenerate face
    F2[1] = F2[1, ::-1]                              # one face flipped
    V2 = np.vstack([V, [[5.0, 5.0, 5.0]]])           # an unreferenced vertex
    Vr, Fr, info = specsimp.repair(V2, F2)
    assert Vr.shape == (6, 3) and Fr.shape == (8, 3)
    assert info["duplicate_faces"] == 1 and info["degenerate_faces"] == 1
    assert info["flipped_faces"] == 1 and info["unreferenced_vertices"] == 1
    assert info["changed"] and info["orientable"] and "duplicate" in info["summary"]
    assert list(info["old_to_new"]) == [0, 1, 2, 3, 4, 5, -1]


def test_simplify_result(bunny):
    V, F = bunny
    r = specsimp.simplify(V, F, target=300, evaluate=False)
    n, m = V.shape[0], r.V.shape[0]
    assert m == 300 and r.report["reached_target"] and "metrics" not in r.report
    assert isinstance(r.P, scipy.sparse.csr_matrix) and r.P.shape == (m, n)
    assert np.abs(np.asarray(r.P.sum(axis=1)).ravel() - 1).max() < 1e-12
    assert r.F.min() >= 0 and r.F.max() < m
    assert np.array_equal(r.input_V, V) and np.array_equal(r.old_to_new, np.arange(n))
    assert r.report["parameters"]["method"] == "fast" and r.report["parameters"]["eval_k"] == 0


def test_simplify_keeps_landmarks(bunny):
    """keep=: the landmarks survive in place, their rows of P are their own columns, and
    Result.kept gives their output indices in the order given (a repeat included)."""
    V, F = bunny
    keep = np.random.default_rng(3).choice(V.shape[0], 20, replace=False)
    keep = np.append(keep, keep[0])
    r = specsimp.simplify(V, F, target=500, keep=keep, evaluate=False)
    assert r.report["reached_target"] and r.V.shape[0] == 500
    assert r.kept.dtype == np.int32 and r.kept.shape == (21,) and r.kept[0] == r.kept[-1]
    assert np.array_equal(r.V[r.kept], V[keep])
    assert (r.P[r.kept] != scipy.sparse.identity(V.shape[0], format="csr")[keep]).nnz == 0
    assert r.report["kept"] == [[int(i), int(o)] for i, o in zip(keep, r.kept)]
    assert specsimp.simplify(V, F, target=500, evaluate=False).kept.shape == (0,)


def test_simplify_keep_is_of_the_given_vertices(sphere):
    """keep= names vertices of V as given: an unreferenced vertex the repairs drop shifts
    the others, and keeping it is a ParameterError."""
    V, F = sphere
    V1, F1 = np.vstack([[9.0, 9.0, 9.0], V]), F + 1
    with pytest.warns(UserWarning, match="unreferenced"):
        r = specsimp.simplify(V1, F1, target=200, keep=[1, 642], method="uniform",
                              evaluate=False)
    assert np.array_equal(r.V[r.kept], V1[[1, 642]])
    with pytest.raises(specsimp.ParameterError, match="vertex 0 is in no face"), \
            pytest.warns(UserWarning):
        specsimp.simplify(V1, F1, target=200, keep=[0], evaluate=False)


@pytest.mark.parametrize("keep,message", [
    ([642], r"out of range \[0, 642\)"), ([-1], "out of range"), ([0.5], "integer"),
    ([[1, 2]], "integer"), ("12", "integer"), (list(range(201)), "more than the target"),
])
def test_simplify_keep_refusals(sphere, keep, message):
    V, F = sphere
    with pytest.raises(specsimp.ParameterError, match=message):
        specsimp.simplify(V, F, target=200, keep=keep, evaluate=False)


def test_simplify_report_has_the_plan():
    V, F = specsimp.read_mesh(data("sphere.obj"))
    r = specsimp.simplify(V, F, target=200, partitions=2, global_k=40, evaluate=False)
    plan = r.report["plan"]
    assert plan["method"] == "fast" and plan["target"] == 200 and plan["k"] == 30
    assert plan["partitions"] == 2 and plan["global_stage"] and plan["global_stage_from"] == 400
    assert plan["global_k"] == 40 and plan["threads"] >= 1
    assert [l["target"] for l in plan["levels"]] == [l["target"] for l in r.report["levels"]]
    assert [l["k"] for l in plan["levels"]] == [30, 40]
    r = specsimp.simplify(V, F, target=200, method="qem", evaluate=False)
    assert r.report["plan"]["levels"] == [] and r.report["plan"]["partitions"] == 0


def test_simplify_final_stage_keywords():
    V, F = specsimp.read_mesh(data("sphere.obj"))  # 642 vertices: one partition
    r = specsimp.simplify(V, F, target=150, evaluate=False)
    levels = r.report["plan"]["levels"]
    assert [(l["target"], l["k"], l["global"], l["cost_head"]) for l in levels] == [
        (450, 30, False, 0), (150, 50, True, 15)]
    assert r.report["options"]["final_stage"] == 3.0 and r.report["options"]["cost_head"] is None
    r = specsimp.simplify(V, F, target=150, final_stage=1.0, evaluate=False)
    assert [l["k"] for l in r.report["plan"]["levels"]] == [30]
    r = specsimp.simplify(V, F, target=150, cost_head=0, global_k=40, evaluate=False)
    assert [(l["k"], l["cost_head"]) for l in r.report["plan"]["levels"]] == [(30, 0), (40, 0)]
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify(V, F, target=150, cost_head=-2)


def test_simplify_step_weight_keyword():
    V, F = specsimp.read_mesh(data("sphere.obj"))  # one partition: step weight 2
    r = specsimp.simplify(V, F, target=300, evaluate=False)
    assert r.report["plan"]["step_weight"] == 2.0 and r.report["options"]["step_weight"] is None
    r0 = specsimp.simplify(V, F, target=300, step_weight=0.0, evaluate=False)
    assert r0.report["plan"]["step_weight"] == 0.0
    assert not np.array_equal(r.V, r0.V)  # the key changed, so did the collapses
    r2 = specsimp.simplify(V, F, target=300, step_weight=2.0, evaluate=False)
    assert np.array_equal(r.V, r2.V) and np.array_equal(r.F, r2.F)
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify(V, F, target=300, step_weight=-0.5)


def test_simplify_polish_keywords(bunny):
    """polish= moves the method's output (same faces) and lowers ||C||_D with the
    closest-point P; the report counts its steps."""
    V, F = bunny
    r = specsimp.simplify(V, F, target=300, evaluate=False)
    p = specsimp.simplify(V, F, target=300, evaluate=False, polish=8, polish_k=30)
    assert np.array_equal(r.F, p.F) and not np.array_equal(r.V, p.V)
    assert 0 < p.report["polish_steps"] <= 8 and r.report["polish_steps"] == 0
    before = specsimp.evaluate(V, F, r.V, r.F, k=30)["CD"]
    after = specsimp.evaluate(V, F, p.V, p.F, k=30)["CD"]
    assert after < before
    Vh, Fh = specsimp.read_mesh(data("camelhead.off"))  # 11,381 vertices
    with pytest.raises(specsimp.ParameterError, match="at most 10000 vertices"):
        specsimp.simplify(Vh, Fh, target=10001, polish=1)
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify(V, F, target=300, polish_move=0.0)


def test_simplify_scale_and_geometric_weight_keywords():
    V, F = specsimp.read_mesh(data("sphere.obj"))  # one partition: geometric weight 30
    r = specsimp.simplify(V, F, target=300, evaluate=False)
    assert r.report["plan"]["geometric_weight"] == 30.0
    assert r.report["options"]["geometric_weight"] is None
    assert r.report["options"]["scale_invariant"] is True
    raw = specsimp.simplify(V, F, target=300, scale_invariant=False, evaluate=False)
    assert raw.report["options"]["scale_invariant"] is False
    assert not np.array_equal(r.V, raw.V)  # the key changed, so did the collapses
    g = specsimp.simplify(V, F, target=300, geometric_weight=30.0, evaluate=False)
    assert np.array_equal(r.V, g.V) and np.array_equal(r.F, g.F)
    with pytest.raises(specsimp.ParameterError):
        specsimp.simplify(V, F, target=300, geometric_weight=-0.5)


def test_simplify_repairs_as_the_cli_does():
    V, F = specsimp.read_mesh(data("sphere.obj"))
    F2 = F.copy()
    F2[5] = F2[5, ::-1]  # against its neighbours (the first face sets the orientation)
    with pytest.warns(UserWarning, match="flipped 1 face"):
        r = specsimp.simplify(V, F2, target=200, evaluate=False)
    assert np.array_equal(np.delete(r.input_F, 5, 0), np.delete(F, 5, 0))
    assert any(np.array_equal(np.roll(r.input_F[5], s), F[5]) for s in range(3))
    assert r.V.shape[0] == 200


def test_simplify_refuses_non_manifold():
    V, F = octahedron()
    V2 = np.vstack([V, [[0.5, 0.5, 2.0]]])
    F2 = np.vstack([F, [[0, 2, 6]]])                 # a third face on edge 0-2
    with pytest.raises(specsimp.InputError, match="split_nonmanifold=True"):
        specsimp.simplify(V2, F2, target=5, evaluate=False)


def moebius():
    """A closed strip of 7 triangles (i, i+1, i+2): a Moebius strip (tests/test_meshes.cpp)."""
    a = 2 * np.pi * np.arange(7) / 7
    V = np.column_stack([np.cos(a), np.sin(a), np.where(np.arange(7) % 2, 0.3, -0.3)])
    F = np.array([[i, (i + 1) % 7, (i + 2) % 7] for i in range(7)], np.int32)
    return V, F


def test_repair_splits_a_bowtie_by_default():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], float)
    F = np.array([[0, 1, 2], [0, 3, 4]], np.int32)
    Vr, Fr, info = specsimp.repair(V, F)
    assert info["split_fan_vertices"] == 1 and info["summary"] == "split 1 non-manifold vertex"
    assert Vr.shape == (6, 3) and list(Fr[1]) == [5, 3, 4]


def test_repair_cuts_or_drops_a_moebius_strip():
    V, F = moebius()
    _, _, info = specsimp.repair(V, F)
    assert not info["orientable"] and info["first_non_orientable_faces"] == 7
    Vc, Fc, info = specsimp.repair(V, F, nonorientable="cut")
    assert info["orientable"] and info["cut_edges"] == 1 and Vc.shape == (9, 3)
    assert set(map(tuple, Vc)) == set(map(tuple, V))           # the same positions
    _, _, same = specsimp.repair(V, F, split_nonmanifold=True)  # None: cut, as --repair
    assert same["cut_edges"] == 1
    Vd, Fd, info = specsimp.repair(V, F, nonorientable="drop")
    assert info["dropped_components"] == 1 and Fd.shape == (0, 3) and Vd.shape == (0, 3)
    with pytest.raises(specsimp.ParameterError, match="nonorientable"):
        specsimp.repair(V, F, nonorientable="glue")


def test_simplify_names_or_repairs_a_non_orientable_component():
    Vs, Fs = specsimp.read_mesh(data("sphere.obj"))
    Vm, Fm = moebius()
    V = np.vstack([Vs, Vm + 5.0])
    F = np.vstack([Fs, Fm + Vs.shape[0]])
    n = Fs.shape[0]
    with pytest.raises(specsimp.InputError) as e:
        specsimp.simplify(V, F, target=300, evaluate=False)
    assert str(e.value) == (
        f"mesh: component 1 (7 faces, face {n} of F among them) is not orientable (a Moebius "
        "strip or similar); nonorientable='cut' cuts it open along a seam, "
        "nonorientable='drop' removes it")
    with pytest.warns(UserWarning, match="dropped 1 non-orientable component"):
        r = specsimp.simplify(V, F, target=300, evaluate=False, nonorientable="drop")
    assert r.input_F.shape == Fs.shape and r.report["parameters"]["nonorientable"] == "drop"
    with pytest.warns(UserWarning, match="cut 1 non-orientable component open"):
        r = specsimp.simplify(V, F, target=300, evaluate=False, split_nonmanifold=True)
    assert r.input_V.shape[0] == V.shape[0] + 2 and r.V.shape[0] == 300


def test_parameter_errors(bunny):
    V, F = bunny
    for kwargs in ({}, {"target": 10, "ratio": 0.5}, {"target": 0}, {"target": 3485},
                   {"ratio": 1.0}, {"target": 10, "method": "best"}, {"target": 10, "k": 0},
                   {"target": 10, "threads": -1}, {"target": 10, "placements": [2.0]},
                   {"target": 10, "cost": "l1"}, {"target": 10, "max_dihedral": float("nan")},
                   {"target": 10, "k": 2.5}, {"target": 10, "progress": 3}):
        with pytest.raises(specsimp.ParameterError):
            specsimp.simplify(V, F, **kwargs)
    with pytest.raises(TypeError):
        specsimp.simplify(V, F, target=10, no_such_option=1)


def test_evaluate_identity_is_perfect(sphere):
    V, F = sphere
    P = scipy.sparse.identity(V.shape[0], format="csr")
    e = specsimp.evaluate(V, F, V, F, P, k=20)
    assert e["k_eval"] == 20 and e["C"].shape == (20, 20)
    assert e["levd"] == 0 and e["eig_rel_err_all"] == 0
    assert e["fine_eigenvalues"] == e["coarse_eigenvalues"]
    assert e["cut_gap"] < 1e-3  # k 20 cuts the sphere's nine-fold eigenvalue (17-25)
    assert [h["t"] for h in e["hks_diag_err"]] == [0.001, 0.01, 0.1]
    assert all(0 <= h["err"] < 1e-8 for h in e["hks_diag_err"])
    assert np.abs(np.abs(np.diag(e["C"])) - 1).max() < 0.05 or e["CD"] < 1e-6
    with pytest.raises(specsimp.InputError):
        specsimp.evaluate(V, F, V, F, P[:10], k=20)


def test_evaluate_diagonal_hks_error_is_its_definition(bunny):
    # hks_diag_err = ||h~ - P h||_M~ / ||P h||_M~ for the diagonal HKS of each unit-area
    # mesh over its first k eigenpairs (evaluate solves k + 1 of each, for cut_gap).
    V, F = bunny
    r = specsimp.simplify(V, F, target=600, evaluate=False)
    k = 40
    e = specsimp.evaluate(V, F, r.V, r.F, r.P, k=k)
    fine, coarse = specsimp.eigs(V, F, k + 1), specsimp.eigs(r.V, r.F, k + 1)
    _, Mc = specsimp.laplacian(r.V, r.F)
    m = Mc.diagonal()
    for h in e["hks_diag_err"]:
        hf = specsimp.heat_kernel_signature(V, F, h["t"], eig=(fine[0][:k], fine[1][:, :k]))
        hc = specsimp.heat_kernel_signature(r.V, r.F, h["t"],
                                            eig=(coarse[0][:k], coarse[1][:, :k]))
        carried = r.P @ hf
        want = np.sqrt(m @ (hc - carried) ** 2 / (m @ carried ** 2))
        assert np.isfinite(h["err"]) and 0 < h["err"] < 1
        assert h["err"] == pytest.approx(want, rel=1e-6), h["t"]


def test_heat_kernel_signature(sphere):
    V, F = sphere
    lam, phi = specsimp.eigs(V, F, 50, unit_area=True)
    h = specsimp.heat_kernel_signature(V, F, 0.01, k=50)
    assert h.shape == (V.shape[0],)
    assert np.allclose(h, (phi ** 2) @ np.exp(-lam * 0.01), rtol=1e-10)
    hs = specsimp.heat_kernel_signature(V, F, [0.001, 0.01], k=50, eig=(lam, phi))
    assert hs.shape == (V.shape[0], 2) and np.allclose(hs[:, 1], h, rtol=1e-12)
    assert np.all(hs[:, 0] >= hs[:, 1])       # heat leaves every point as t grows
    ref = specsimp.heat_kernel_signature(V, F, 0.01, reference=7, eig=(lam, phi))
    assert np.allclose(ref, phi @ (np.exp(-lam * 0.01) * phi[7]), rtol=1e-10)
    with pytest.raises(specsimp.ParameterError):
        specsimp.heat_kernel_signature(V, F, -1.0, eig=(lam, phi))
    with pytest.raises(specsimp.ParameterError):
        specsimp.heat_kernel_signature(V, F, 0.1, reference=V.shape[0], eig=(lam, phi))


def test_one_scale_for_every_function(sphere):
    V, F = sphere
    _, M_raw = specsimp.laplacian(V, F, unit_area=False)
    area = M_raw.diagonal().sum()
    assert abs(area - 1) > 0.5  # else both scales would agree and this test show nothing
    eig = specsimp.eigs(V, F, 30)
    assert eig.unit_area and np.array_equal(eig.values, specsimp.eigs(V, F, 30, True).values)
    e = specsimp.evaluate(V, F, V, F, P=scipy.sparse.identity(V.shape[0]), k=29)
    assert np.allclose(e["fine_eigenvalues"][1:], eig.values[1:29], rtol=1e-8)
    h = specsimp.heat_kernel_signature(V, F, 0.01, k=30)
    assert np.allclose(h, specsimp.heat_kernel_signature(V, F, 0.01, eig=eig), rtol=1e-12)
    # Raw-scale eigenpairs give the raw-scale HKS when asked for it...
    raw = specsimp.eigs(V, F, 30, unit_area=False)
    h_raw = specsimp.heat_kernel_signature(V, F, 0.01, k=30, unit_area=False)
    assert np.allclose(h_raw, specsimp.heat_kernel_signature(V, F, 0.01, eig=raw, unit_area=False))
    assert np.abs(h_raw / h - 1).max() > 0.1  # a different function
    # ...and are refused where the unit-area one is asked for: flagged or not, or mixed.
    with pytest.raises(specsimp.ParameterError, match="unit_area=True"):
        specsimp.heat_kernel_signature(V, F, 0.01, eig=raw)
    with pytest.raises(specsimp.ParameterError, match="not M-orthonormal on the unit-area"):
        specsimp.heat_kernel_signature(V, F, 0.01, eig=(raw.values, raw.vectors))
    with pytest.raises(specsimp.ParameterError, match="not the eigenvalue"):
        specsimp.heat_kernel_signature(V, F, 0.01, eig=(raw.values, eig.vectors))
    with pytest.raises(specsimp.ParameterError, match="shapes"):
        specsimp.heat_kernel_signature(V, F, 0.01, eig=(eig.values, eig.vectors[:-1]))
    # scipy's solver on laplacian()'s matrices gives the same (unit-area) eigenpairs.
    L, M = specsimp.laplacian(V, F)
    lam, phi = scipy.sparse.linalg.eigsh(L, k=10, M=M, sigma=-1e-3)
    assert np.allclose(lam[1:], eig.values[1:10], rtol=1e-8)
    specsimp.heat_kernel_signature(V, F, 0.01, eig=(lam, phi))  # accepted


def test_unreachable_target_warns(sphere):
    V, F = sphere
    with pytest.warns(UserWarning, match="target not reached") as caught:
        r = specsimp.simplify(V, F, target=2, evaluate=False)
    assert not r.report["reached_target"] and r.V.shape[0] > 2
    assert r.report["message"] in str(caught[-1].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert specsimp.simplify(V, F, target=200, evaluate=False).report["reached_target"]


def test_progress_and_exceptions_from_it(bunny):
    V, F = bunny
    calls = []
    specsimp.simplify(V, F, target=1000, evaluate=False,
                      progress=lambda phase, f: calls.append((phase, f)))
    assert calls and all(0 <= f <= 1 for _, f in calls)
    assert [f for _, f in calls] == sorted(f for _, f in calls)
    assert calls[-1][1] == 1.0

    def boom(phase, f):
        raise ZeroDivisionError("from the callback")
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        specsimp.simplify(V, F, target=1000, evaluate=False, progress=boom)


def test_progress_returning_false_cancels(bunny):
    V, F = bunny
    with pytest.raises(specsimp.Cancelled):
        specsimp.simplify(V, F, target=1000, evaluate=False, progress=lambda p, f: False)


def test_cancelled_run_stops_the_evaluations_early_eigensolve(bunny):
    # With two threads the input's eigenpairs for the evaluation are computed while the
    # simplification runs; a cancelled run stops that solve too, and raises.
    V, F = bunny
    with pytest.raises(specsimp.Cancelled):
        specsimp.simplify(V, F, target=1000, threads=2, eval_k=30,
                          progress=lambda p, f: False)
    two = specsimp.simplify(V, F, target=1000, threads=2, eval_k=30)
    one = specsimp.simplify(V, F, target=1000, threads=1, eval_k=30)
    assert two.report["metrics"] == one.report["metrics"]
    assert two.report["metrics"]["CL"] > 0


def test_gil_is_released(bunny):
    V, F = bunny
    box = {}
    worker = threading.Thread(target=lambda: box.update(
        r=specsimp.simplify(V, F, target=300, evaluate=False)))
    spins = 0
    worker.start()
    while worker.is_alive():
        spins += 1
        worker.join(0.001)
    assert box["r"].V.shape[0] == 300
    # With the GIL held for the whole run this thread could not have looped meanwhile.
    assert spins > 50
