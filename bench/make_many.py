#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes one OFF mesh of many components: a main mesh and N ellipsoids of random axes,
sizes (2-12 % of the main mesh's bounding-box diagonal) and orientations, floating above
it (seeded, so the same file every time). The "many components" case of bench/quality.sh:
a model with dozens of small parts, whose zero eigenvalues (one per component) carry
nothing, whose small parts lie above the low spectrum, and whose areas set the scale of
every eigenvalue of the unit-area mesh.
usage: make_many.py OUT.off MAIN_MESH SPHERE_MESH [N=43] [SEED=1]   (OBJ or OFF, triangles)"""
import sys

import numpy as np

from make_multi import read, write_off


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, main_path, sphere_path = sys.argv[1:4]
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 43
    rng = np.random.default_rng(int(sys.argv[5]) if len(sys.argv) > 5 else 1)
    V0, F0 = read(main_path)
    Vs, Fs = read(sphere_path)
    V0 = np.asarray(V0, float)
    Vs = np.asarray(Vs, float)
    Vs = Vs - Vs.mean(axis=0)
    Vs /= np.linalg.norm(Vs, axis=1).max()
    lo, hi = V0.min(axis=0), V0.max(axis=0)
    diag = np.linalg.norm(hi - lo)
    parts = [(V0, np.asarray(F0, int))]
    for _ in range(n):
        axes = rng.uniform(0.5, 1.6, 3)
        size = diag * rng.uniform(0.02, 0.12)
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        centre = lo + (hi - lo) * rng.uniform(0.0, 1.0, 3)
        centre[2] = hi[2] + (hi - lo)[2] * rng.uniform(0.2, 1.5)
        parts.append(((Vs * axes) @ Q.T * size / 2 + centre, np.asarray(Fs, int)))
    V, F, offset = [], [], 0
    for Vp, Fp in parts:
        V.append(Vp)
        F.append(Fp + offset)
        offset += len(Vp)
    write_off(out, np.vstack(V), np.vstack(F), digits=9)


if __name__ == "__main__":
    main()
