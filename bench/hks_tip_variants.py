#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The single-source heat kernel at a tip for option variants of one simplification.

usage: hks_tip_variants.py CLI IN TARGET "NAME|OPTIONS" ...   (with PYTHONPATH=build/python)

For each variant: `CLI simplify IN -o OUT --target TARGET OPTIONS`, then compare's "HKS
err" (t = 0.01, unit area, the first 100 eigenpairs, closest-point P) from the vertex
farthest from the area centroid, with the coarse source at the nearest coarse vertex and
interpolated at the closest point (bench/hks_sources.py); the kernel's mean relative bias
within 0.2 of the tip (coarse minus fine, mass-weighted: positive when the heat stays too
close to the tip); the median interpolated error over 60 random sources (seed 1); and
eval's ‖C‖_L, ‖C‖_D, L_evd 1-15 and error 1-100. Prints Markdown rows
(bench/results/hks-sources.md).
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

import specsimp
from hks_sources import T_DEFAULT as T, area, coarse_sources, kernel, tip_and_sources, \
    transfer_error


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    cli, src, target, variants = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    V, F = specsimp.read_mesh(src)[:2]
    _, M = specsimp.laplacian(V, F)
    m = M.diagonal()
    lam, phi = specsimp.eigs(V, F, 100)
    tip, sources = tip_and_sources(V, m, 60)
    print("| variant | tip: nearest vertex | tip: interpolated | bias within 0.2 of the tip | "
          "sources: median, interpolated | ‖C‖_L | ‖C‖_D | L_evd 1-15 | err 1-100 |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for variant in variants:
            name, _, options = variant.partition("|")
            out = os.path.join(work, "out.off")
            subprocess.run([cli, "simplify", src, "-o", out, "--target", target, "--quiet",
                            "--no-eval", "--overwrite"] + options.split(), check=True)
            Vc, Fc = specsimp.read_mesh(out)[:2]
            P = specsimp.prolongation(V, F, Vc, Fc).tocsr()  # coarse x fine: closest point
            at = specsimp.prolongation(Vc, Fc, V, F).tocsr()  # fine x coarse
            _, Mc = specsimp.laplacian(Vc, Fc)
            mc = Mc.diagonal()
            lc, pc = specsimp.eigs(Vc, Fc, 100)
            err = lambda h, Ph: transfer_error(h, Ph, mc)
            Ph = P @ kernel(lam, phi, phi[tip], T)
            x_near, x_interp = coarse_sources(Vc, pc, at, V[tip], tip)
            h_near = kernel(lc, pc, x_near, T)
            near = np.linalg.norm(Vc - V[tip], axis=1) / np.sqrt(area(V, F)) < 0.2
            bias = (np.average((h_near - Ph)[near], weights=mc[near]) /
                    np.average(Ph[near], weights=mc[near]))
            spread = np.median([err(kernel(lc, pc, coarse_sources(Vc, pc, at, V[s], s)[1], T),
                                    P @ kernel(lam, phi, phi[s], T)) for s in sources])
            ev = specsimp.evaluate(V, F, Vc, Fc)
            print(f"| {name} | {err(h_near, Ph):.4f} | {err(kernel(lc, pc, x_interp, T), Ph):.4f} | "
                  f"{100 * bias:+.1f} % | {spread:.4f} | {ev['CL']:.4g} | {ev['CD']:.4g} | "
                  f"{ev['levd']:.3g} | {ev['eig_rel_err_all']:.4g} |", flush=True)


if __name__ == "__main__":
    main()
