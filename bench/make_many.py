#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes one OFF mesh of many components: a main mesh and N ellipsoids of random axes,
sizes (2-12 % of the main mesh's bounding-box diagonal) and orientations, floating above
it (seeded, so the same file every time). The "many components" case of bench/quality.sh:
a model with dozens of small parts, whose zero eigenvalues (one per component) carry
nothing, whose small parts lie above the low spectrum, and whose areas set the scale of
every eigenvalue of the unit-area mesh.
usage: make_many.py OUT.off MAIN_MESH SPHERE_MESH [N=43] [SEED=1]   (OBJ or OFF, triangles)"""
import numpy as np

from make_multi import main_and_part, write_off


def main():
    out, V0, F0, Vs, Fs, n, rng = main_and_part(__doc__, 1)
    lo, hi = V0.min(axis=0), V0.max(axis=0)
    diag = np.linalg.norm(hi - lo)
    parts = [(V0, F0)]
    for _ in range(n):
        axes = rng.uniform(0.5, 1.6, 3)
        size = diag * rng.uniform(0.02, 0.12)
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        centre = lo + (hi - lo) * rng.uniform(0.0, 1.0, 3)
        centre[2] = hi[2] + (hi - lo)[2] * rng.uniform(0.2, 1.5)
        parts.append(((Vs * axes) @ Q.T * size / 2 + centre, Fs))
    V, F, offset = [], [], 0
    for Vp, Fp in parts:
        V.append(Vp)
        F.append(Fp + offset)
        offset += len(Vp)
    write_off(out, np.vstack(V), np.vstack(F), digits=9)


if __name__ == "__main__":
    main()
