#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Simplify a mesh and transfer a scalar function to the coarse mesh with P.

    python3 examples/transfer_function.py \
        [MESH] [--target N] [--out transfer.png]

from any directory, with specsimp installed (docs/python.md) or PYTHONPATH=build/python
and /usr/bin/python3; MESH defaults to the source tree's tests/data/bunny.off.

The function is the heat kernel signature at t = 0.01 (unit area) on the fine mesh;
f_coarse = P @ f_fine. Both are drawn as coloured vertices, side by side.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import specsimp  # noqa: E402

# The source tree's bunny, wherever the script is run from.
DEFAULT_MESH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data",
                            "bunny.off")


def draw(ax, V, F, f, title):
    """A mesh seen along -z, faces coloured by the mean of f over their corners (drawn
    back to front)."""
    F = F[np.argsort(V[F, 2].mean(axis=1))]
    tri = ax.tripcolor(V[:, 0], V[:, 1], F, facecolors=f[F].mean(axis=1), cmap="viridis",
                       shading="flat", edgecolors="none")
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.axis("off")
    return tri


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh", nargs="?", default=DEFAULT_MESH)
    ap.add_argument("--target", type=int, default=500)
    ap.add_argument("--out", default="transfer.png")
    args = ap.parse_args()

    V, F = specsimp.read_mesh(args.mesh)
    r = specsimp.simplify(V, F, target=args.target)
    f = specsimp.heat_kernel_signature(r.input_V, r.input_F, 0.01)
    fc = r.P @ f  # rows of P sum to 1: a weighted average of fine values

    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    draw(axes[0], r.input_V, r.input_F, f, f"fine: {r.input_V.shape[0]} vertices")
    tri = draw(axes[1], r.V, r.F, fc, f"coarse: {r.V.shape[0]} vertices, P @ f")
    tri.set_clim(f.min(), f.max())
    fig.suptitle("heat kernel signature, t = 0.01 (unit area)")
    fig.savefig(args.out, dpi=120)
    m = r.report["metrics"]
    print(f"{args.out}: L_evd(1-15) {m['levd']:.3g}, ||C||_L {m['CL']:.3g}")


if __name__ == "__main__":
    main()
