# SPDX-License-Identifier: GPL-3.0-or-later
"""Per-vertex attributes: read from a file, given by the user, carried through P."""

import warnings

import numpy as np
import pytest

import specsimp


def colored_ply(V, F):
    head = (f"ply\nformat ascii 1.0\nelement vertex {len(V)}\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float quality\nproperty short label\n"
            f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    rows = [f"{x!r} {y!r} {z!r} {(i * 37) % 256} {i % 256} 7 {np.float32(z)!r} {i % 3 - 1}"
            for i, (x, y, z) in enumerate(V)]
    return head + "\n".join(rows) + "\n" + "".join(f"3 {a} {b} {c}\n" for a, b, c in F)


def test_file_attributes_read_carried_and_written(tmp_path, sphere):
    V, F = sphere
    (tmp_path / "c.ply").write_text(colored_ply(V, F))
    V2, F2, attrs = specsimp.read_mesh(tmp_path / "c.ply", attributes=True)
    assert np.array_equal(V2, V)
    assert set(attrs) == {"color", "quality", "label"}
    assert attrs["color"].shape == (len(V), 3) and attrs["color"].dtype == np.uint8
    assert attrs["quality"].shape == (len(V),) and attrs["quality"].dtype == np.float32
    assert attrs["label"].dtype == np.int16
    assert specsimp.read_mesh(tmp_path / "c.ply")[0].shape == V.shape  # (V, F) as before

    r = specsimp.simplify(V2, F2, target=150, evaluate=False, attributes=attrs)
    n = r.V.shape[0]
    assert r.attributes["color"].shape == (n, 3) and r.attributes["color"].dtype == np.uint8
    assert r.attributes["quality"].shape == (n,) and r.attributes["quality"].dtype == np.float32
    assert set(np.unique(r.attributes["label"])) <= {-1, 0, 1}
    expected = (r.P @ attrs["quality"].astype(np.float64)).astype(np.float32)
    assert np.array_equal(r.attributes["quality"], expected)

    specsimp.write_mesh(tmp_path / "out.ply", r.V, r.F, r.attributes)
    text = (tmp_path / "out.ply").read_text()
    assert "property uchar red\nproperty uchar green\nproperty uchar blue\n" in text
    assert "property float quality\nproperty short label\n" in text
    _, _, back = specsimp.read_mesh(tmp_path / "out.ply", attributes=True)
    for name, values in r.attributes.items():
        assert back[name].dtype == values.dtype and np.array_equal(back[name], values), name


def test_user_attributes_through_P(sphere):
    V, F = sphere
    f = V @ np.array([0.5, -1.0, 2.0]) + 3.0
    normals = V / np.linalg.norm(V, axis=1)[:, None]
    r = specsimp.simplify(V, F, target=100, evaluate=False,
                          attributes={"f": f, "normal": normals, "ids": np.arange(len(V))})
    assert np.array_equal(r.attributes["f"], r.P @ f)
    assert np.allclose(r.attributes["f"], (r.P @ V) @ np.array([0.5, -1.0, 2.0]) + 3.0,
                       atol=1e-12)
    assert r.attributes["normal"].shape == (100, 3)
    assert np.allclose(np.linalg.norm(r.attributes["normal"], axis=1), 1.0)
    assert r.attributes["ids"].dtype == np.int32  # int64 comes back as int32
    assert specsimp.simplify(V, F, target=100, evaluate=False).attributes == {}
    with pytest.raises(specsimp.InputError, match="shape"):
        specsimp.simplify(V, F, target=100, attributes={"f": f[:-1]})
    with pytest.raises(specsimp.InputError, match="not finite"):
        specsimp.simplify(V, F, target=100, attributes={"f": f * np.nan})


def test_obj_seam_warns(tmp_path):
    (tmp_path / "seam.obj").write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\n"
        "f 1/1/1 2/1/1 3/3/1\nf 2/4/1 4/4/1 3/3/1\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _, _, attrs = specsimp.read_mesh(tmp_path / "seam.obj", attributes=True)
    assert list(attrs) == ["normal"] and attrs["normal"].shape == (4, 3)
    assert len(caught) == 1 and "seam" in str(caught[0].message)
