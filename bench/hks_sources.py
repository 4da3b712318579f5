#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The single-source heat kernel error from many sources (bench/results/hks-sources.md).

usage: hks_sources.py COMPARE_DIR [COMPARE_DIR ...]   (with PYTHONPATH=build/python)
env:   SOURCES=60 TIMES=0.01,0.1 METHODS=fast,qem

COMPARE_DIR is the --out directory of `specsimp compare IN --target N --methods fast,qem`
(input.off, METHOD/mesh.off, METHOD/P_closest.mtx). compare's "HKS err" is the error
||h~ - P h||_M~ / ||P h||_M~ of the kernel h = k_t(x0, .) from one vertex x0 (the one
farthest from the area centroid, a tip), where the coarse kernel starts at the coarse
vertex nearest x0. This tool computes that error from the tip and from SOURCES random
vertices (a fixed seed), with the coarse source taken two ways: the nearest coarse vertex
(compare's), and the point of the coarse surface closest to x0, the coarse eigenvectors
interpolated there (barycentric, specsimp.prolongation()), which leaves out where the
coarse vertices happen to lie. Prints Markdown rows: per mesh, method and time, the tip's
errors and the median over the sources, and how many sources each method wins.
"""
import os
import sys

import numpy as np
import scipy.io

import specsimp


T_DEFAULT = 0.01  # compare's --hks-t


def area(V, F):
    """The surface area of (V, F) as given."""
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]),
                                axis=1).sum()


def tip_and_sources(V, mass, count):
    """compare's reference vertex (farthest from the area centroid) and `count` random
    vertices (seed 1)."""
    centroid = (mass[:, None] * V).sum(0) / mass.sum()
    tip = int(np.argmax(np.linalg.norm(V - centroid, axis=1)))
    return tip, np.random.default_rng(1).choice(len(V), count, replace=False)


def kernel(values, vectors, at, t):
    """k_t(x0, .) = sum_i exp(-lambda_i t) phi_i(x0) phi_i(.), `at` the phi_i(x0)."""
    return vectors @ (np.exp(-values * t) * at)


def transfer_error(h, Ph, mass):
    """compare's ||h~ - P h||_M~ / ||P h||_M~."""
    return np.sqrt((mass * (h - Ph) ** 2).sum()) / np.sqrt((mass * Ph ** 2).sum())


def coarse_sources(Vc, pc, at, x0, s):
    """The coarse eigenvectors at fine vertex s (position x0): at the nearest coarse vertex
    (compare's) and interpolated at its closest point (`at`: fine x coarse prolongation)."""
    nearest = int(np.argmin(np.linalg.norm(Vc - x0, axis=1)))
    return pc[nearest], at[s].toarray().ravel() @ pc


def main():
    dirs = sys.argv[1:]
    if not dirs:
        sys.exit(__doc__)
    count = int(os.environ.get("SOURCES", "60"))
    times = [float(t) for t in os.environ.get("TIMES", f"{T_DEFAULT},0.1").split(",")]
    methods = os.environ.get("METHODS", "fast,qem").split(",")
    print("| mesh | t | method | tip: nearest vertex | tip: interpolated | sources: median, "
          "nearest vertex | sources: median, interpolated | sources won, interpolated |")
    print("|---|---|---|---|---|---|---|---|")
    for d in dirs:
        V, F = specsimp.read_mesh(f"{d}/input.off")[:2]
        _, M = specsimp.laplacian(V, F)
        m = M.diagonal()
        lam, phi = specsimp.eigs(V, F, 100)
        tip, random = tip_and_sources(V, m, count)
        sources = list(random) + [tip]
        coarse = {}
        for meth in methods:
            Vc, Fc = specsimp.read_mesh(f"{d}/{meth}/mesh.off")[:2]
            P = scipy.io.mmread(f"{d}/{meth}/P_closest.mtx").tocsr()
            _, Mc = specsimp.laplacian(Vc, Fc)
            lc, pc = specsimp.eigs(Vc, Fc, 100)
            at = specsimp.prolongation(Vc, Fc, V, F).tocsr()  # fine x coarse
            coarse[meth] = (Vc, P, Mc.diagonal(), lc, pc, at)
        name = os.path.basename(os.path.normpath(d))
        for t in times:
            errs = {}
            for meth in methods:
                Vc, P, mc, lc, pc, at = coarse[meth]
                near, interp = [], []
                for s in sources:
                    Ph = P @ kernel(lam, phi, phi[s], t)
                    x_near, x_interp = coarse_sources(Vc, pc, at, V[s], s)
                    near.append(transfer_error(kernel(lc, pc, x_near, t), Ph, mc))
                    interp.append(transfer_error(kernel(lc, pc, x_interp, t), Ph, mc))
                errs[meth] = (np.array(near), np.array(interp))
            best = np.min([errs[mm][1][:-1] for mm in methods], axis=0)
            for meth in methods:
                near, interp = errs[meth]
                won = int(np.sum(interp[:-1] <= best))
                print(f"| {name} | {t:g} | {meth} | {near[-1]:.4f} | {interp[-1]:.4f} | "
                      f"{np.median(near[:-1]):.4f} | {np.median(interp[:-1]):.4f} | "
                      f"{won}/{count} |")


if __name__ == "__main__":
    main()
