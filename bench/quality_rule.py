#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Applies the acceptance rule for changes to the engine's choices to two quality tables.

usage: quality_rule.py OLD.md NEW.md [METHOD]

OLD.md and NEW.md are tables written by bench/summarize_compare.py (bench/quality.sh).
For METHOD (default fast) it prints, per metric, the geometric mean of NEW / OLD over
the meshes both tables hold (closest-point P; the rule: at most 1.03), every cell that
moved by more than 10 %, and the cells where METHOD beat QEM in OLD and does not in NEW.
Exits 1 when a geometric mean is above 1.03 or a won cell turned into a loss.
Meshes whose table notes a narrow cut (the input's eigenvalues k_eval and k_eval + 1 a
near-repeated pair: ‖C‖_L and ‖C‖_D hinge on how an output splits it) are marked on
those two metrics' lines, and their geometric means are also given without them; the
verdict counts every cell.
"""
import math
import re
import sys

METRICS = ["‖C‖_L", "‖C‖_D", "L_evd 1-15", "err 1-15", "err 1-100"]


NARROW = set()  # meshes with a narrow cut in either table


def read(path):
    """{mesh heading: {method: [five closest-point metrics]}}; adds narrow cuts to NARROW."""
    rows, mesh = {}, None
    for line in open(path, encoding="utf-8"):
        m = re.match(r"## (\S+): (\d+) -> (\d+) vertices", line)
        if m:
            mesh = f"{m.group(1)} -> {m.group(3)}"
            rows[mesh] = {}
            continue
        if mesh and line.startswith("Narrow cut:"):
            NARROW.add(mesh)
            continue
        cells = [c.strip().strip("*") for c in line.strip().strip("|").split("|")]
        if mesh and len(cells) >= 11 and cells[5] == "closest":
            rows[mesh][cells[0]] = [float(c) for c in cells[6:11]]
    return rows


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    old, new = read(sys.argv[1]), read(sys.argv[2])
    method = sys.argv[3] if len(sys.argv) == 4 else "fast"
    meshes = [m for m in new if m in old and method in old[m] and method in new[m]]
    if not meshes:
        sys.exit("no mesh with " + method + " in both tables")
    status = 0
    print(f"{len(meshes)} meshes: " + ", ".join(meshes))
    for i, name in enumerate(METRICS):
        logs = [math.log(new[m][method][i] / old[m][method][i]) for m in meshes
                if old[m][method][i] > 0 and new[m][method][i] > 0]
        g = math.exp(sum(logs) / len(logs)) if logs else float("nan")
        flag = "" if g <= 1.03 else "  ABOVE 1.03"
        status |= g > 1.03
        wide = [math.log(new[m][method][i] / old[m][method][i]) for m in meshes
                if m not in NARROW and old[m][method][i] > 0 and new[m][method][i] > 0]
        aside = ""
        if i < 2 and wide and len(wide) < len(logs):
            aside = f"   (without the narrow cuts: {math.exp(sum(wide) / len(wide)):.3f})"
        print(f"  {name:10s} geometric mean new/old {g:.3f}{flag}{aside}")
    for m in meshes:
        for i, name in enumerate(METRICS):
            a, b = old[m][method][i], new[m][method][i]
            cut = " (narrow cut)" if i < 2 and m in NARROW else ""
            if a > 0 and abs(b / a - 1) > 0.10:
                print(f"  moved > 10 %: {m} {name} {a:.4g} -> {b:.4g} ({100 * (b / a - 1):+.0f} %){cut}")
            q_old = old[m].get("qem", [math.inf] * 5)[i]
            q_new = new[m].get("qem", old[m].get("qem", [math.inf] * 5))[i]
            if a < q_old and not b < q_new:
                print(f"  won cell lost: {m} {name} {b:.4g} against QEM's {q_new:.4g}{cut}")
                status = 1
    sys.exit(status)


if __name__ == "__main__":
    main()
