# SPDX-License-Identifier: GPL-3.0-or-later
"""Bad arrays raise specsimp exceptions (InputError, ParameterError, NumericalError),
never crash: a few hundred random bad inputs from a fixed seed, to every function."""

import os

import numpy as np
import pytest

import specsimp
from conftest import octahedron

V0, F0 = octahedron()


def pick(rng, items):
    return items[int(rng.integers(len(items)))]


def bad_vertices(rng):
    n = V0.shape[0]
    choice = rng.integers(12)
    if choice == 0:
        return rng.random((n, int(rng.choice([1, 2, 4]))))
    if choice == 1:
        return rng.random(int(rng.integers(0, 20)))
    if choice == 2:
        return np.zeros((0, 3))
    if choice in (3, 4):
        V = V0.copy()
        V[rng.integers(n), rng.integers(3)] = rng.choice([np.nan, np.inf, -np.inf])
        return V
    if choice == 5:
        return V0.astype(object)
    if choice == 6:
        return V0.astype(complex)
    if choice == 7:
        return V0 > 0
    if choice == 8:
        return pick(rng, [None, "V", 3.0, [[1, 2], [3]], {"a": 1}])
    if choice == 9:
        return rng.random((n, 3, 2))
    if choice == 10:
        return V0.astype("datetime64[s]") if rng.random() < 0.5 else V0.astype("U8")
    return V0 * rng.choice([1e300, 1e-300])  # finite but degenerate: may work or refuse


def bad_faces(rng):
    n, m = V0.shape[0], F0.shape[0]
    F = F0.astype(rng.choice([np.int32, np.int64, np.float64, np.uint16]))
    choice = rng.integers(10)
    if choice == 0:
        F = F.astype(np.int64)
        F[rng.integers(m), rng.integers(3)] = -int(rng.integers(1, 2**31 - 1))
        return F
    if choice == 1:
        F = F.astype(np.int64)
        F[rng.integers(m), rng.integers(3)] = int(rng.choice([n, n + 1, 2**31, 2**40]))
        return F
    if choice == 2:
        F = F.astype(float)
        F[rng.integers(m), rng.integers(3)] = rng.choice([np.nan, np.inf, 0.5])
        return F
    if choice == 3:
        return F[:, :2]
    if choice == 4:
        return np.zeros((0, 3), np.int32)
    if choice == 5:
        return F.astype(object)
    if choice == 6:
        return pick(rng, [None, "F", [[0, 1, 2], [1, 2]], 7])
    if choice == 7:
        return F.ravel()
    if choice == 8:
        return np.full((m, 3), 2**63 - 1, np.uint64)
    # In range but arbitrary: non-manifold, degenerate, unreferenced vertices.
    return rng.integers(0, n, size=(int(rng.integers(1, 12)), 3))


CALLS = [
    lambda V, F: specsimp.laplacian(V, F),
    lambda V, F: specsimp.repair(V, F),
    lambda V, F: specsimp.eigs(V, F, 2),
    lambda V, F: specsimp.simplify(V, F, target=4, evaluate=False),
    lambda V, F: specsimp.simplify(V, F, target=4, eval_k=3),
    lambda V, F: specsimp.evaluate(V0, F0, V, F, k=3),
    lambda V, F: specsimp.heat_kernel_signature(V, F, 0.1, k=3),
]


@pytest.mark.filterwarnings("ignore:specsimp")  # what the repairs changed
def test_random_bad_inputs(tmp_path):
    rng = np.random.default_rng(20261216)
    outcomes = {"raised": 0, "worked": 0}
    for case in range(300):
        if case % 3 == 0:
            V, F = bad_vertices(rng), F0
        elif case % 3 == 1:
            V, F = V0, bad_faces(rng)
        else:
            V, F = bad_vertices(rng), bad_faces(rng)
        calls = CALLS + [lambda V, F: specsimp.write_mesh(tmp_path / f"{case}.off", V, F)]
        call = calls[case % len(calls)]
        try:
            call(V, F)
            outcomes["worked"] += 1
        except specsimp.Error:
            outcomes["raised"] += 1
    assert outcomes["raised"] > 200, outcomes


@pytest.mark.parametrize("P", [np.full((6, 6), np.nan), np.ones((5, 6)), "P",
                               np.eye(6, dtype=complex), np.eye(6)[::-1] * -1])
def test_bad_projection(P):
    with pytest.raises(specsimp.Error):
        specsimp.evaluate(V0, F0, V0, F0, P, k=3)


def test_layouts_and_dtypes_give_the_same_result(sphere):
    V, F = sphere
    want = specsimp.simplify(V, F, target=400, evaluate=False)
    Vbig = np.zeros((V.shape[0], 6))
    Vbig[:, ::2] = V
    variants = [(np.asfortranarray(V), F.astype(np.int64)), (Vbig[:, ::2], F.astype(np.uint32)),
                (V.astype(np.float32).astype(np.float64), F),  # other positions: other output
                (V.tolist(), np.asfortranarray(F.astype(np.float64)))]
    for i, (Vx, Fx) in enumerate(variants):
        got = specsimp.simplify(Vx, Fx, target=400, evaluate=False)
        same = np.array_equal(got.V, want.V) and np.array_equal(got.F, want.F)
        assert same == (i != 2), i
    lam = specsimp.eigs(V.astype(np.float32), F.astype(np.int16), 5)[0]
    assert np.allclose(lam, specsimp.eigs(V.astype(np.float32).astype(float), F, 5)[0])


def test_long_double_beyond_float64_is_not_finite():
    if np.finfo(np.longdouble).max <= np.finfo(np.float64).max:
        pytest.skip("long double is float64 here")
    V = V0.astype(np.longdouble)
    V[2, 1] = np.longdouble("1e400")  # finite as a long double, inf as a double
    with pytest.raises(specsimp.InputError, match="vertex 2 has a coordinate that is not finite"):
        specsimp.laplacian(V, F0)
    with pytest.raises(specsimp.ParameterError, match="placement_margin: expected a finite"):
        specsimp.simplify(V0, F0, target=4, placement_margin=np.longdouble("1e400"))
    P = np.full((V0.shape[0], V0.shape[0]), 1.0 / V0.shape[0], dtype=np.longdouble)
    P[0, 0] = np.longdouble("1e400")
    with pytest.raises(specsimp.InputError, match="not finite"):
        specsimp.evaluate(V0, F0, V0, F0, P=P, k=3)


def test_file_names_that_name_no_file(tmp_path):
    real = tmp_path / "a.obj"
    specsimp.write_mesh(real, V0, F0)
    # The system would read the name up to the NUL: a.obj, another file than the one named.
    for name in (str(real) + "\0.off", os.fsencode(real) + b"\0x"):
        with pytest.raises(specsimp.InputError, match="NUL"):
            specsimp.read_mesh(name)
        with pytest.raises(specsimp.InputError, match="NUL"):
            specsimp.write_mesh(name, V0, F0)
    # A str that no bytes encode (a lone high surrogate is not from os.fsdecode).
    with pytest.raises(specsimp.InputError, match="cannot be encoded"):
        specsimp.read_mesh(str(tmp_path / "\ud800.obj"))
    with pytest.raises(specsimp.InputError, match="expected a file name"):
        specsimp.read_mesh(3)


def test_undecodable_file_names_work_as_bytes_and_as_str(tmp_path):
    raw = os.path.join(os.fsencode(tmp_path), b"caf\xe9.obj")  # Latin-1: not UTF-8
    specsimp.write_mesh(raw, V0, F0)
    V, F = specsimp.read_mesh(os.fsdecode(raw))  # a str holding a surrogate escape
    assert V.shape == V0.shape and F.shape == F0.shape
    V, F = specsimp.read_mesh(raw)
    assert V.shape == V0.shape
