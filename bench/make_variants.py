#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes a defective variant of a shared mesh, the kinds users bring that the quality
tables do not hold (held-out checks of a default, bench/results/speed.md session 14):
  noise    vertices moved along their normals, normal noise of 0.3 mean edge lengths
  holes    the faces within 12 random balls (radius 4 % of the bounding box) removed
  slivers  the faces beyond the median x split at their centroid, twice (sliver fans)
usage: make_variants.py noise|holes|slivers IN OUT.off   (OBJ or OFF, triangles; seed 7)"""
import sys

import numpy as np

from make_multi import read, write_off


def vertex_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N = np.zeros_like(V)
    for j in range(3):
        np.add.at(N, F[:, j], n)
    return N / np.maximum(np.linalg.norm(N, axis=1), 1e-30)[:, None]


def without_unused(V, F):
    used = np.unique(F)
    new_id = -np.ones(len(V), int)
    new_id[used] = np.arange(len(used))
    return V[used], new_id[F]


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("noise", "holes", "slivers"):
        sys.exit(__doc__.strip().splitlines()[-1])
    kind, src, out = sys.argv[1:]
    V, F = read(src)
    F = np.array(F)
    rng = np.random.default_rng(7)
    edge = np.linalg.norm(V[F[:, 0]] - V[F[:, 1]], axis=1).mean()
    if kind == "noise":
        V = V + vertex_normals(V, F) * rng.normal(0.0, 0.3 * edge, len(V))[:, None]
    elif kind == "holes":
        centres = V[rng.choice(len(V), 12, replace=False)]
        radius = 0.04 * (V.max(axis=0) - V.min(axis=0)).max()
        centroids = V[F].mean(axis=1)
        keep = np.ones(len(F), bool)
        for c in centres:
            keep &= np.linalg.norm(centroids - c, axis=1) > radius
        V, F = without_unused(V, F[keep])
    else:
        for _ in range(2):
            centroids = V[F].mean(axis=1)
            split = centroids[:, 0] > np.median(V[:, 0])
            ids = len(V) + np.arange(split.sum())
            a, b, c = F[split].T
            F = np.concatenate([F[~split], np.stack([a, b, ids], 1), np.stack([b, c, ids], 1),
                                np.stack([c, a, ids], 1)])
            V = np.concatenate([V, centroids[split]])
    write_off(out, V, F)
    print(out, len(V), "vertices", len(F), "faces")


if __name__ == "__main__":
    main()
