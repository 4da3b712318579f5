#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes synthetic `specsimp compare` output directories for the plots script.

    /usr/bin/python3 tests/plots_fixture.py DIR            synthetic tori
    /usr/bin/python3 tests/plots_fixture.py DIR MESH.off   MESH as input and as a
                                                           fake method output "copy"

The data is made up but shaped like the real thing: an input mesh and several
"method" meshes (coarser tori), ascending eigenvalues starting at 0, a near-diagonal
functional map C with sign flips and seeded noise ("own" written as a dense Matrix
Market array, "closest" as a coordinate file), and an HKS-like field
offset + exp(-d^2 / 4t) / (4 pi t), d = distance to the input's reference vertex.
Everything is deterministic (fixed seeds). Needs numpy and scipy.
"""

import json
import math
import os
import sys

import numpy as np
import scipy.io
import scipy.sparse

K_EVAL = 30
HKS_T = 0.01


def torus(n_major, n_minor, major=1.0, minor=0.4):
    """A closed triangulated torus: (vertices (n,3), faces (m,3)), y is the axis."""
    u = 2 * np.pi * np.arange(n_major) / n_major
    v = 2 * np.pi * np.arange(n_minor) / n_minor
    uu, vv = np.meshgrid(u, v, indexing="ij")
    ring = major + minor * np.cos(vv)
    verts = np.stack([ring * np.cos(uu), minor * np.sin(vv), ring * np.sin(uu)], -1)
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    a = i * n_minor + j
    b = ((i + 1) % n_major) * n_minor + j
    c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
    d = i * n_minor + (j + 1) % n_minor
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                            np.stack([a, c, d], -1).reshape(-1, 3)])
    return verts.reshape(-1, 3), faces


def write_off(path, vertices, faces):
    """ASCII OFF with a comment and blank lines (readers must tolerate them)."""
    with open(path, "w") as f:
        f.write("OFF\n# written by plots_fixture.py\n")
        f.write(f"{len(vertices)} {len(faces)} 0\n\n")
        f.writelines("%.9g %.9g %.9g\n" % tuple(p) for p in vertices.tolist())
        f.write("\n")
        f.writelines("3 %d %d %d\n" % tuple(t) for t in faces.tolist())


def fake_eigenvalues(k, distortion):
    """Ascending, first 0; `distortion` scales a relative error growing with index."""
    i = np.arange(k, dtype=np.float64)
    lam = 4 * np.pi * i * (1.0 + 0.05 * np.sin(i))
    lam = np.maximum.accumulate(lam)
    return (lam * (1.0 + distortion * (i / k) ** 1.5)).tolist()


def fake_fmap(k, noise, seed):
    """Near-diagonal C with random signs, a 3-wide noisy band and leakage."""
    rng = np.random.default_rng(seed)
    c = np.diag(rng.choice([-1.0, 1.0], size=k) * (1.0 - noise * np.arange(k) / k))
    for off in (1, 2, 3):
        band = noise * rng.normal(size=k - off) * np.arange(k - off) / k
        c += np.diag(band, off) + np.diag(band[::-1], -off)
    c[k // 2:, k // 2:] += 0.3 * noise * rng.normal(size=(k - k // 2, k - k // 2))
    return c


def fake_hks(vertices, center, offset, t=HKS_T):
    """offset + exp(-d^2 / 4t) / (4 pi t): a small offset gives a large dynamic range
    (log colour scale), offset 1 a small one (linear scale)."""
    d2 = np.sum((vertices - center) ** 2, axis=1)
    return offset + np.exp(-d2 / (4 * t)) / (4 * np.pi * t)


def write_values(path, values):
    with open(path, "w") as f:
        f.writelines("%.17g\n" % v for v in values)


def make_compare_dir(root, input_mesh, methods, reference_vertex=0, name="input",
                     hks_offset=1.0):
    """Writes DIR/compare.json and its files.

    input_mesh: (vertices, faces); methods: list of dicts with "name", "mesh"
    (vertices, faces), "own" (bool: write C_own too), "distortion", "noise".
    Returns the parsed compare.json document."""
    os.makedirs(root, exist_ok=True)
    v_in, f_in = input_mesh
    center = v_in[reference_vertex]
    write_off(os.path.join(root, "input.off"), v_in, f_in)
    write_values(os.path.join(root, "input_hks.txt"), fake_hks(v_in, center, hks_offset))
    doc = {
        "input": {"name": name, "mesh": "input.off", "vertices": len(v_in),
                  "eigenvalues": fake_eigenvalues(K_EVAL, 0.0),
                  "hks": "input_hks.txt"},
        "hks": {"t": HKS_T, "reference_vertex": int(reference_vertex)},
        "k_eval": K_EVAL,
        "methods": [],
    }
    for seed, m in enumerate(methods):
        sub = os.path.join(root, m["name"])
        os.makedirs(sub, exist_ok=True)
        v, f = m["mesh"]
        write_off(os.path.join(sub, "mesh.off"), v, f)
        write_values(os.path.join(sub, "hks.txt"), fake_hks(v, center, hks_offset))
        c_files = {}
        closest = fake_fmap(K_EVAL, m["noise"], seed)
        scipy.io.mmwrite(os.path.join(sub, "C_closest.mtx"),
                         scipy.sparse.coo_matrix(closest))
        c_files["closest"] = f"{m['name']}/C_closest.mtx"
        if m.get("own"):
            own = fake_fmap(K_EVAL, 0.5 * m["noise"], 100 + seed)
            scipy.io.mmwrite(os.path.join(sub, "C_own.mtx"), own)   # dense "array"
            c_files["own"] = f"{m['name']}/C_own.mtx"
        doc["methods"].append({
            "name": m["name"], "mesh": f"{m['name']}/mesh.off", "vertices": len(v),
            "eigenvalues": fake_eigenvalues(K_EVAL, m["distortion"]),
            "C": c_files, "hks": f"{m['name']}/hks.txt"})
    with open(os.path.join(root, "compare.json"), "w") as f:
        json.dump(doc, f, indent=1)
    return doc


def make_synthetic(root):
    """Input torus (1152 v) and three coarser tori; "uniform" has no own P; HKS
    with a large dynamic range (log colour scale)."""
    methods = [
        {"name": "exact", "mesh": torus(24, 12), "own": True,
         "distortion": 0.02, "noise": 0.1},
        {"name": "qem", "mesh": torus(20, 10), "own": True,
         "distortion": 0.2, "noise": 0.4},
        {"name": "uniform", "mesh": torus(16, 8), "own": False,
         "distortion": 0.5, "noise": 0.8},
    ]
    return make_compare_dir(root, torus(48, 24), methods, reference_vertex=5,
                            name="torus", hks_offset=1e-3)


def make_from_mesh(root, vertices, faces, name="mesh", reference_vertex=0):
    """The given mesh as the input and as a fake method output "copy"; HKS with a
    small dynamic range (linear colour scale)."""
    methods = [{"name": "copy", "mesh": (vertices, faces), "own": True,
                "distortion": 0.05, "noise": 0.2}]
    return make_compare_dir(root, (vertices, faces), methods, reference_vertex, name)


def main():
    if len(sys.argv) not in (2, 3):
        print("usage: plots_fixture.py DIR [MESH.off]", file=sys.stderr)
        return 1
    if len(sys.argv) == 2:
        make_synthetic(sys.argv[1])
    else:
        here = os.path.dirname(os.path.abspath(__file__))
        sys.path.insert(0, os.path.join(here, "..", "scripts"))
        import specsimp_plots
        v, f = specsimp_plots.read_off(sys.argv[2])
        make_from_mesh(sys.argv[1], v, f,
                       os.path.splitext(os.path.basename(sys.argv[2]))[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
