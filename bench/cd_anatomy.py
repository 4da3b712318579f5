#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""What ||C||_D of a coarse mesh is made of (bench/results/cd-anatomy.md).

usage: cd_anatomy.py FINE COARSE [COARSE ...]   (with PYTHONPATH=build/python)
env:   K=100 (k_eval)

||C||_D = ||C^T C - I||_F, C = Phi~^T M~ P Phi over the first K eigenpairs of each mesh
(unit area, closest-point P: row i of P samples the fine surface at coarse vertex i), as
`specsimp eval`. With every coarse eigenvector U (the coarse mesh is small: a dense
solve), Q = U^T M~ P Phi holds all coarse coefficients of the sampled fine
eigenfunctions, and C is Q's first K rows, so

    C^T C - I = (G - I) - R,   G = Q^T Q = Phi^T P^T M~ P Phi,   R = Q[K:]^T Q[K:]:

G - I is the sampling's error (how far the coarse vertices and their mass integrate the
fine eigenfunctions' products), R the energy of P Phi beyond the coarse mesh's first K
eigenvectors (the leak across the cut). Prints, per coarse mesh, ||C||_D and the two
norms, the leak of each block of 20 fine modes (trace of R over the block), the
coarse eigenvalues' signed relative error per block and over the 20 past the cut, and
error 1-K (specsimp eval's: the fine mesh's zero eigenvalue left out).
"""
import os
import sys

import numpy as np
import scipy.linalg

import specsimp


def anatomy(V, F, Phi, mu, Vc, Fc, k):
    """The split of ||C||_D for one coarse mesh (see the module's text)."""
    Lc, Mc = specsimp.laplacian(Vc, Fc, unit_area=True)
    Mc = Mc.toarray()
    w, U = scipy.linalg.eigh(Lc.toarray(), Mc)  # M~-orthonormal, ascending
    P = specsimp.prolongation(V, F, Vc, Fc)  # coarse x fine: the fine surface at coarse vertices
    Q = U.T @ (Mc @ (P @ Phi))
    C = Q[:k]
    I = np.eye(k)
    leak = Q[k:].T @ Q[k:]
    per_mode_leak = (Q[k:] ** 2).sum(0)
    # The first k eigenvalues of each, the fine mesh's zero one left out (specsimp eval's
    # error 1-k): modes 2..k, blocks of 20 by mode number.
    signed = np.zeros(k)
    signed[1:] = (w[1:k] - mu[1:k]) / mu[1:k]
    # Past the cut: coarse eigenvalues k+1..k+20 against the fine ones.
    past = (w[k:k + 20] - mu[k:k + 20]) / mu[k:k + 20]
    return {
        "CD": float(np.linalg.norm(C.T @ C - I)),
        "sampling": float(np.linalg.norm(Q.T @ Q - I)),
        "leak": float(np.linalg.norm(leak)),
        "leak_blocks": [float(per_mode_leak[i:i + 20].sum()) for i in range(0, k, 20)],
        "signed_blocks": [float(signed[max(1, i):i + 20].mean()) for i in range(0, k, 20)],
        "err_all": float(np.abs(signed[1:]).mean()),
        "signed_past": float(past.mean()),
    }


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    k = int(os.environ.get("K", "100"))
    V, F = specsimp.read_mesh(sys.argv[1])
    fine = specsimp.eigs(V, F, k + 20, unit_area=True)
    Phi, mu = fine.vectors[:, :k], fine.values
    print("| coarse | ‖C‖_D | ‖G − I‖ (sampling) | ‖R‖ (leak past the cut) | leak of fine modes "
          "1-20 / … / 81-100 | signed eigenvalue error, same blocks | the same, modes %d-%d | "
          "error 1-%d |" % (k + 1, k + 20, k))
    print("|---|---|---|---|---|---|---|---|")
    for path in sys.argv[2:]:
        Vc, Fc = specsimp.read_mesh(path)
        a = anatomy(V, F, Phi, mu, Vc, Fc, k)
        print("| %s | %.3f | %.3f | %.3f | %s | %s | %+.4f | %.4f |" % (
            os.path.basename(path), a["CD"], a["sampling"], a["leak"],
            " / ".join("%.3f" % x for x in a["leak_blocks"]),
            " / ".join("%+.4f" % x for x in a["signed_blocks"]), a["signed_past"], a["err_all"]))


if __name__ == "__main__":
    main()
