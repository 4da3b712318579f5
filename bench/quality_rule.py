#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Applies the acceptance rule for changes to the engine's choices to two quality tables.

usage: quality_rule.py OLD.md NEW.md [METHOD] [--outputs DIR CLI]

OLD.md and NEW.md are tables written by bench/summarize_compare.py (bench/quality.sh).
For METHOD (default fast) it prints, per metric, the geometric mean of NEW / OLD over
the meshes both tables hold (closest-point P; the rule: at most 1.03), every cell that
moved by more than 10 %, and the cells where METHOD beat QEM in OLD and does not in NEW.
Exits 1 when a geometric mean is above 1.03 or a won cell turned into a loss.
Meshes whose table notes a narrow cut (the input's eigenvalues k_eval and k_eval + 1 a
near-repeated pair: ‖C‖_L and ‖C‖_D hinge on how an output splits it) are marked on
those two metrics' lines, and their geometric means are also given without them; the
verdict counts every cell.
With --outputs DIR CLI (DIR: the quality.sh work directory of NEW, WORK/SET, holding
NAME_TARGET/input.off and NAME_TARGET/METHOD/mesh.off; CLI: a specsimp binary), each won
cell lost on a narrow cut is evaluated again at k_eval 95 and 105 (`CLI eval --k`),
METHOD's new output against QEM's (`CLI simplify --method qem` when DIR has none), and
printed beside the verdict, which does not change.
"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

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


NEIGHBOUR_CUTS = (95, 105)


def at_neighbour_cuts(outputs, cli, mesh, method, metric):
    """METHOD's and QEM's `metric` (0: ‖C‖_L, 1: ‖C‖_D) at k_eval NEIGHBOUR_CUTS for the
    case `mesh` ("name -> target") of the quality.sh directory `outputs`."""
    name, target = mesh.split(" -> ")
    case = os.path.join(outputs, f"{name}_{target}")
    source = os.path.join(case, "input.off")
    key = "CL" if metric == 0 else "CD"
    with tempfile.TemporaryDirectory() as work:
        qem = os.path.join(case, "qem", "mesh.off")
        if not os.path.exists(qem):
            qem = os.path.join(work, "qem.off")
            subprocess.run([cli, "simplify", source, "-o", qem, "--target", target,
                            "--method", "qem", "--quiet", "--no-eval"], check=True)
        values = {}
        for who, out in ((method, os.path.join(case, method, "mesh.off")), ("qem", qem)):
            values[who] = [json.loads(subprocess.run(
                [cli, "eval", source, out, "--k", str(k), "--json"], check=True,
                capture_output=True, text=True).stdout)[key] for k in NEIGHBOUR_CUTS]
    return values


def main():
    args = sys.argv[1:]
    outputs = cli = None
    if "--outputs" in args:
        i = args.index("--outputs")
        if len(args) < i + 3:
            sys.exit(__doc__)
        outputs, cli = args[i + 1], args[i + 2]
        del args[i:i + 3]
    if len(args) not in (2, 3):
        sys.exit(__doc__)
    old, new = read(args[0]), read(args[1])
    method = args[2] if len(args) == 3 else "fast"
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
                if cut and outputs:
                    v = at_neighbour_cuts(outputs, cli, m, method, i)
                    ks = " / ".join(str(k) for k in NEIGHBOUR_CUTS)
                    print(f"    at k_eval {ks}: {method} "
                          + " / ".join(f"{x:.4g}" for x in v[method]) + " against QEM's "
                          + " / ".join(f"{x:.4g}" for x in v["qem"]))
    sys.exit(status)


if __name__ == "__main__":
    main()
