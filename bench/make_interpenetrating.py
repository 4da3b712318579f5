#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes one OFF mesh of many interpenetrating components, the kind of a character
model with clothes, eyes and accessories: a main mesh and N ellipsoids of random axes
(1.5-6 % of the main mesh's bounding-box diagonal) and orientations, each centred on a
random vertex of the main mesh (so half of it lies inside), every fourth one open (its
cap above 0.6 of its height removed: a boundary loop). Seeded: the same file every time.
Unlike make_many.py's floating parts, a closest-point P (the evaluation of a mesh made
without one) can map a coarse vertex of one part onto another part's surface here.
usage: make_interpenetrating.py OUT.off MAIN_MESH SPHERE_MESH [N=43] [SEED=3]"""
import numpy as np

from make_multi import main_and_part, write_off


def main():
    out, V0, F0, Vs, Fs, n, rng = main_and_part(__doc__, 3)
    diag = np.linalg.norm(V0.max(axis=0) - V0.min(axis=0))
    Vall, Fall, offset = [V0], [F0], len(V0)
    for i in range(n):
        centre = V0[rng.integers(len(V0))]
        axes = diag * rng.uniform(0.015, 0.06, 3)
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        V, F = (Vs * axes) @ Q.T + centre, Fs
        if i % 4 == 0:  # open: the cap's faces dropped, its vertices renumbered
            F = F[Vs[F].mean(axis=1)[:, 2] < 0.6]
            used = np.unique(F)
            remap = -np.ones(len(V), int)
            remap[used] = np.arange(len(used))
            V, F = V[used], remap[F]
        Vall.append(V)
        Fall.append(F + offset)
        offset += len(V)
    write_off(out, np.vstack(Vall), np.vstack(Fall))


if __name__ == "__main__":
    main()
