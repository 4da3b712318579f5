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
import sys

import numpy as np

from make_multi import read, write_off


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, main_path, sphere_path = sys.argv[1:4]
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 43
    rng = np.random.default_rng(int(sys.argv[5]) if len(sys.argv) > 5 else 3)
    V0, F0 = read(main_path)
    V0, F0 = np.asarray(V0, float), np.asarray(F0)
    Vs, Fs = read(sphere_path)
    Vs, Fs = np.asarray(Vs, float), np.asarray(Fs)
    Vs -= Vs.mean(axis=0)
    Vs /= np.linalg.norm(Vs, axis=1).max()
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
