#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes one OFF mesh holding several shared meshes side by side (separate components):
the "several components" case of bench/quality.sh.
usage: make_multi.py OUT.off MESH [MESH ...]   (OBJ or OFF, triangles)
Each mesh is scaled to unit bounding-box diagonal and placed on a line, 1.5 apart."""
import sys

import numpy as np


def read(path):
    V, F = [], []
    with open(path) as f:
        if path.lower().endswith(".off"):
            tokens = f.read().split()
            nv, nf = int(tokens[1]), int(tokens[2])
            V = np.array(tokens[4:4 + 3 * nv], float).reshape(nv, 3)
            rest = tokens[4 + 3 * nv:]
            i = 0
            for _ in range(nf):
                k = int(rest[i])
                F.append([int(x) for x in rest[i + 1:i + 1 + k]])
                i += 1 + k
            return V, F
        for line in f:
            p = line.split()
            if p and p[0] == "v":
                V.append([float(x) for x in p[1:4]])
            elif p and p[0] == "f":
                F.append([int(x.split("/")[0]) - 1 for x in p[1:]])
    return np.array(V), F


def write_off(path, V, F, digits=17):
    """OFF with V's coordinates at `digits` significant digits; F: faces of any size."""
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for p in V:
            f.write(" ".join(f"{x:.{digits}g}" for x in p[:3]) + "\n")
        for face in F:
            f.write(f"{len(face)} " + " ".join(map(str, face)) + "\n")


def main_and_part(doc, default_seed):
    """The arguments OUT.off MAIN_MESH PART_MESH [N=43] [SEED] of make_many.py and
    make_interpenetrating.py (exits with `doc` when they are missing): the output path,
    the main mesh (float vertices, integer faces), the part mesh centred at its vertex
    mean and scaled to a largest vertex distance of 1, N and the seeded generator."""
    if len(sys.argv) < 4:
        sys.exit(doc)
    out, main_path, part_path = sys.argv[1:4]
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 43
    rng = np.random.default_rng(int(sys.argv[5]) if len(sys.argv) > 5 else default_seed)
    V0, F0 = read(main_path)
    Vs, Fs = read(part_path)
    Vs = np.asarray(Vs, float)
    Vs = Vs - Vs.mean(axis=0)
    Vs /= np.linalg.norm(Vs, axis=1).max()
    return out, np.asarray(V0, float), np.asarray(F0, int), Vs, np.asarray(Fs, int), n, rng


def main():
    out, paths = sys.argv[1], sys.argv[2:]
    Vs, Fs, offset = [], [], 0
    for i, path in enumerate(paths):
        V, F = read(path)
        V = V - V.min(axis=0)
        V = V / np.linalg.norm(V.max(axis=0)) + np.array([1.5 * i, 0, 0])
        Vs.append(V)
        Fs += [[c + offset for c in face] for face in F]
        offset += len(V)
    write_off(out, np.vstack(Vs), Fs)


if __name__ == "__main__":
    main()
