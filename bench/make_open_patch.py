#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""An open patch of a closed mesh, the kind of a one-sided scan (a face, a front view):
the faces whose centroid lies beyond a plane normal to one axis, largest connected piece.

usage: make_open_patch.py IN OUT AXIS QUANTILE   (with PYTHONPATH=build/python)

AXIS 0, 1 or 2 (x, y, z); the plane passes at that quantile of the vertices' coordinate
along the axis (0.5: the median), and the faces beyond it are kept. Used for held-out
checks of open shapes (bench/results/open-patches.md).
"""
import sys

import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

import specsimp
from make_variants import without_unused


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    src, out, axis, quantile = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
    V, F = specsimp.read_mesh(src)[:2]
    keep = F[V[F].mean(1)[:, axis] > np.quantile(V[:, axis], quantile)]
    # faces sharing a vertex are connected; the largest piece
    faces = np.repeat(np.arange(len(keep)), 3)
    incidence = scipy.sparse.csr_matrix((np.ones(len(faces)), (faces, keep.ravel())),
                                        shape=(len(keep), len(V)))
    _, label = scipy.sparse.csgraph.connected_components(incidence @ incidence.T,
                                                         directed=False)
    keep = keep[label == np.bincount(label).argmax()]
    V, keep = without_unused(V, keep)
    specsimp.write_mesh(out, V, keep)
    print(f"{out}: {len(V)} vertices, {len(keep)} faces")


if __name__ == "__main__":
    main()
