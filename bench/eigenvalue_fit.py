#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A probe: fit a coarse mesh's eigenvalues to the fine mesh's by moving its vertices
(bench/results/cd-anatomy.md, "Fitting the eigenvalues afterwards").

usage: eigenvalue_fit.py FINE COARSE [COARSE ...]   (with PYTHONPATH=build/python)
env:   K=100 (eigenvalues fitted)  HEAD=0 (with HEAD > 0 the residuals past the first
       HEAD weigh sqrt(HEAD / K))  CAP=0 (> 0: no vertex moves more than CAP times its
       mean edge length)  ITERATIONS=30

Gradient descent with backtracking on J = sum_i (w_i (lambda~_i A~ - lambda_i) /
lambda_i)^2 over the first K nonzero eigenvalues at unit area (lambda~ of the coarse
mesh's cotangent L and barycentric M, A~ its area), a step taken only when J falls and
no triangle's normal turns by 60 degrees or more from its start. The derivative of a
simple eigenvalue is phi^T (dL - lambda dM) phi: on a triangle, phi^T L phi contributes
|g|^2 / 4A with g = sum_c phi_c e_c (e_c the edge opposite corner c), phi^T M phi
contributes (A / 3) sum_c phi_c^2. Prints eval's metrics before and after.
"""
import os
import sys

import numpy as np
import scipy.linalg

import specsimp


def triangles(X, F):
    """Corners, areas, unit normals and dA/dx of each corner (n_faces x 3 each)."""
    xa, xb, xc = X[F[:, 0]], X[F[:, 1]], X[F[:, 2]]
    N = np.cross(xb - xa, xc - xa)
    norm = np.linalg.norm(N, axis=1)
    n = N / norm[:, None]
    dA = [0.5 * np.cross(xb - xc, n), 0.5 * np.cross(xc - xa, n), 0.5 * np.cross(xa - xb, n)]
    return (xa, xb, xc), 0.5 * norm, n, dA


def spectrum(X, F, k):
    L, M = specsimp.laplacian(X, F, unit_area=False)
    return scipy.linalg.eigh(L.toarray(), M.toarray(), subset_by_index=[0, k])


def residuals(X, F, mu, weight, k):
    w, U = spectrum(X, F, k)
    area = triangles(X, F)[1].sum()
    r = weight * (w[1:k + 1] * area - mu) / mu
    return float(r @ r), w, U, area, r


def gradient(X, F, w, U, area, r, mu, weight, k):
    """dJ/dX."""
    (xa, xb, xc), A, _, dA = triangles(X, F)
    d_area = np.zeros_like(X)
    for c in range(3):
        np.add.at(d_area, F[:, c], dA[c])
    G = np.zeros_like(X)
    for j in range(k):
        i = j + 1
        p = U[:, i]
        pa, pb, pc = p[F[:, 0]], p[F[:, 1]], p[F[:, 2]]
        g = pa[:, None] * (xc - xb) + pb[:, None] * (xa - xc) + pc[:, None] * (xb - xa)
        E = (g * g).sum(1) / (4 * A)
        q = (pa * pa + pb * pb + pc * pc) / 3.0
        s = (pb - pc, pc - pa, pa - pb)  # dg/dx of each corner, times the identity
        dlam = np.zeros_like(X)
        for c in range(3):
            np.add.at(dlam, F[:, c], g * (s[c] / (2 * A))[:, None]
                      - (E / A)[:, None] * dA[c] - w[i] * q[:, None] * dA[c])
        G += 2 * r[j] * weight[j] / mu[j] * (area * dlam + w[i] * d_area)
    return G


def mean_edge_length(X, F):
    E = np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    length = np.linalg.norm(X[E[:, 0]] - X[E[:, 1]], axis=1)
    total, count = np.zeros(len(X)), np.zeros(len(X))
    for end in (0, 1):
        np.add.at(total, E[:, end], length)
        np.add.at(count, E[:, end], 1)
    return total / np.maximum(count, 1)


def fit(X0, F, mu, weight, k, iterations, cap):
    X = X0.copy()
    J, w, U, area, r = residuals(X, F, mu, weight, k)
    normals0 = triangles(X0, F)[2]
    limit = cap * mean_edge_length(X0, F)
    step = None
    for _ in range(iterations):
        G = gradient(X, F, w, U, area, r, mu, weight, k)
        if step is None:
            step = 0.05 * np.sqrt(area / len(F)) / np.abs(G).max()
        while True:
            Xn = X - step * G
            if cap > 0:
                D = Xn - X0
                scale = np.minimum(1.0, limit / np.maximum(np.linalg.norm(D, axis=1), 1e-300))
                Xn = X0 + D * scale[:, None]
            if (triangles(Xn, F)[2] * normals0).sum(1).min() > 0.5:
                trial = residuals(Xn, F, mu, weight, k)
                if trial[0] < J:
                    break
            step *= 0.5
            if step < 1e-12:
                return X, J
        X, (J, w, U, area, r) = Xn, trial
        step *= 1.5
    return X, J


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    k = int(os.environ.get("K", "100"))
    head = int(os.environ.get("HEAD", "0"))
    cap = float(os.environ.get("CAP", "0"))
    iterations = int(os.environ.get("ITERATIONS", "30"))
    V, F = specsimp.read_mesh(sys.argv[1])
    mu = specsimp.eigs(V, F, k + 1, unit_area=True).values[1:k + 1]
    weight = np.ones(k)
    if head:
        weight[head:] = np.sqrt(head / k)
    for path in sys.argv[2:]:
        Vc, Fc = specsimp.read_mesh(path)
        J0 = residuals(Vc, Fc, mu, weight, k)[0]
        X, J = fit(Vc, Fc, mu, weight, k, iterations, cap)
        for name, Y in (("as is", Vc), ("fitted", X)):
            e = specsimp.evaluate(V, F, Y, Fc)
            print("%s %-7s CL %.3f CD %.3f L_evd %.3g err 1-15 %.4g err 1-100 %.4g" % (
                os.path.basename(path), name, e["CL"], e["CD"], e["levd"],
                e["eig_rel_err_first"], e["eig_rel_err_all"]))
        move = np.linalg.norm(X - Vc, axis=1).mean() / mean_edge_length(Vc, Fc).mean()
        print("  J %.4g -> %.4g, mean move %.3f mean edge lengths" % (J0, J, move))


if __name__ == "__main__":
    main()
