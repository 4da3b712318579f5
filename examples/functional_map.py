#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The functional map between a fine mesh and its simplification, drawn.

    python3 examples/functional_map.py \
        [MESH] [--target N] [--k 50] [--out fmap.png]

from any directory, with specsimp installed (docs/python.md) or PYTHONPATH=build/python
and /usr/bin/python3; MESH defaults to the source tree's tests/data/bunny.off.

C = Phi~^T M~ P Phi maps the fine Laplace-Beltrami eigenbasis to the coarse one (unit
area, thesis Eq. 4.1). A simplification that preserves the spectrum gives a C close to
diagonal (up to signs, and rotations within repeated eigenvalues): |C| is drawn.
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh", nargs="?", default=DEFAULT_MESH)
    ap.add_argument("--target", type=int, default=500)
    ap.add_argument("--k", type=int, default=50)
    ap.add_argument("--out", default="fmap.png")
    args = ap.parse_args()

    V, F = specsimp.read_mesh(args.mesh)
    r = specsimp.simplify(V, F, target=args.target, evaluate=False)
    e = specsimp.evaluate(r.input_V, r.input_F, r.V, r.F, r.P, k=args.k)
    C = e["C"]

    fig, ax = plt.subplots(figsize=(6, 5))
    im = ax.imshow(np.abs(C), cmap="magma", vmin=0, vmax=1)
    ax.set_xlabel("fine eigenfunction")
    ax.set_ylabel("coarse eigenfunction")
    ax.set_title(f"|C|, {V.shape[0]} -> {r.V.shape[0]} vertices\n"
                 f"||C||_L {e['CL']:.3g}  ||C||_D {e['CD']:.3g}")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"{args.out}: diagonal |C_ii| mean {np.abs(np.diag(C)).mean():.3f}")


if __name__ == "__main__":
    main()
