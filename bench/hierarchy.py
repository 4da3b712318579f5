#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""What a hierarchy (`simplify --levels`) costs and keeps: per mesh, the wall time of the
hierarchy run and of one run to its coarsest level (both --no-eval, twice each, the
faster kept), and each level's metrics (k 100, the method's own P) against a run of its
own to the same count and against QEM's (`--method qem`) at that count.
Writes bench/results/hierarchy.md.

    bench/hierarchy.py [BUILD] [MESHDIR] [WORK_DIR]
    env: CASES="bunny.off:2000,1000,500 armadillo.off:20000,5000,1000"
"""
import datetime
import json
import os
import platform
import subprocess
import sys
import time

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
MESHES = sys.argv[2] if len(sys.argv) > 2 else "../shared/meshes"
WORK = sys.argv[3] if len(sys.argv) > 3 else "/tmp/specsimp-hierarchy"
CASES = os.environ.get("CASES", "bunny.off:2000,1000,500 camel.off:4000,1500,800 "
                       "armadillo.off:20000,5000,1000,500").split()
CLI = os.path.join(BUILD, "specsimp")
METRICS = [("CL", "‖C‖_L"), ("CD", "‖C‖_D"), ("levd", "L_evd 1-15"),
           ("eig_rel_err_all", "err 1-100")]


def run(*args):
    t = time.monotonic()
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if p.returncode not in (0, 3):
        sys.exit(f"{' '.join(map(str, args))}: {p.stderr.strip()}")
    return time.monotonic() - t


def evaluate(mesh, out, P):
    p = subprocess.run([CLI, "eval", mesh, out, "--P", P, "--k", "100", "--json"],
                       capture_output=True, text=True, check=True)
    return json.loads(p.stdout)


def main():
    os.makedirs(WORK, exist_ok=True)
    rows, times = [], []
    for case in CASES:
        name, levels = case.split(":")
        counts = [int(c) for c in levels.split(",")]
        mesh = os.path.join(MESHES, name)
        stem = os.path.splitext(name)[0]
        base = os.path.join(WORK, stem)
        print(f"== {stem} -> {levels}", file=sys.stderr)
        t_h = min(run("simplify", mesh, "--levels", levels, "-o", f"{base}_h{{n}}.off",
                      "--P", f"{base}_h{{n}}.mtx", "--no-eval", "-q") for _ in range(2))
        t_one = min(run("simplify", mesh, "--target", min(counts), "-o", f"{base}_one.off",
                        "--no-eval", "-q") for _ in range(2))
        times.append((stem, levels, t_h, t_one))
        for n in counts:
            direct = f"{base}_d{n}"
            run("simplify", mesh, "--target", n, "-o", direct + ".off", "--P", direct + ".mtx",
                "--no-eval", "-q")
            qem = f"{base}_q{n}"
            run("simplify", mesh, "--target", n, "--method", "qem", "-o", qem + ".off", "--P",
                qem + ".mtx", "--no-eval", "-q")
            h = evaluate(mesh, f"{base}_h{n}.off", f"{base}_h{n}.mtx")
            d = evaluate(mesh, direct + ".off", direct + ".mtx")
            q = evaluate(mesh, qem + ".off", qem + ".mtx")
            rows.append((stem, n, h, d, q))
    date = datetime.date.today().isoformat()
    lines = [
        "# Hierarchies: one run for every level", "",
        f"{date}, {platform.node() or 'this machine'} ({os.cpu_count()} cores), "
        f"`bench/hierarchy.py {BUILD} {MESHES}`, the default method (fast); times: the faster "
        "of two runs.", "",
        "## Time (wall seconds, --no-eval)", "",
        "| mesh | levels | hierarchy | one run to the coarsest | ratio |", "|---|---|---|---|---|"]
    for stem, levels, t_h, t_one in times:
        lines.append(f"| {stem} | {levels} | {t_h:.2f} | {t_one:.2f} | {t_h / t_one:.2f} |")
    lines += ["", "## Each level against a run of its own and QEM at that count (k 100, own P)",
              "", "hierarchy / own run / QEM (the hierarchy's level over its own run in "
              "brackets; > 1: the hierarchy's level is worse); in bold where the hierarchy's "
              "level beats QEM.", "",
              "| mesh | level | " + " | ".join(label for _, label in METRICS) + " |",
              "|---|---|" + "---|" * len(METRICS)]
    wins = cells_total = 0
    for stem, n, h, d, q in rows:
        cells = []
        for key, _ in METRICS:
            a, b, c = h[key], d[key], q[key]
            first = f"**{a:.4g}**" if a < c else f"{a:.4g}"
            wins += a < c
            cells_total += 1
            ratio = f" ({a / b:.2f})" if b else ""
            cells.append(f"{first} / {b:.4g} / {c:.4g}{ratio}")
        lines.append(f"| {stem} | {n} | " + " | ".join(cells) + " |")
    lines += ["", f"The hierarchy's levels beat QEM in {wins} of {cells_total} cells."]
    out = "bench/results/hierarchy.md"
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
