#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The acceptance rule for changes to the engine's choices, over ensembles of runs.

usage: quality_ensemble.py SET OLD_DIR NEW_DIR [--qem TABLE] [--method M]
       quality_ensemble.py SET DIR [--method M]

OLD_DIR and NEW_DIR hold one subdirectory per run (any names, e.g. the --key-seed of
each run of bench/quality_seeds.sh), each with quality-SET.md written by
bench/quality.sh. One run of the greedy engine is one trajectory: keys that differ by a
relative 1e-5 (far below the estimates' own error) break near-ties the other way and
move single cells by tens of percent (bench/results/rule-noise.md). So this compares
the runs' means instead of single runs:

- per metric, the geometric mean over meshes of NEW / OLD, each side the geometric mean
  of its runs (the rule: at most 1.03), with a 95 % interval from the runs' spread
  (the per-mesh variances of the log means, added over meshes; a side of one run is
  given the other side's spread);
- per mesh and metric, the runs' spread (the standard deviation of the logs, as a
  factor) beside the change of the means, and cells moved by more than 10 %;
- the cells whose OLD mean beats QEM and whose NEW mean does not (QEM's closest-point
  values from TABLE, a quality table that holds a qem row per mesh; default
  bench/results/quality-SET.md).

Exits 1 when a geometric mean is above 1.03 or a won cell turned into a loss.

With one directory: the spread of its runs, per mesh and metric (a Markdown table of
the geometric mean, the smallest and largest value, and the standard deviation of the
logs as a factor), and per metric the median of those factors.
"""
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from quality_rule import METRICS, NARROW, read  # noqa: E402


def runs(directory, set_name):
    """[(run name, table)] of the runs under `directory` that hold quality-SET.md."""
    if not os.path.isdir(directory):
        sys.exit(f"quality_ensemble.py: no directory {directory}")
    out = []
    for name in sorted(os.listdir(directory)):
        path = os.path.join(directory, name, f"quality-{set_name}.md")
        if os.path.isfile(path):
            out.append((name, read(path)))
    return out


def log_stats(values):
    """Mean and sample variance of the logs of positive values (variance 0 for one)."""
    logs = [math.log(v) for v in values if v > 0]
    if not logs:
        return float("nan"), float("nan")
    return statistics.fmean(logs), statistics.variance(logs) if len(logs) > 1 else 0.0


def spread_table(set_name, directory, method):
    """Prints the spread of the runs under `directory` (one directory's usage)."""
    found = runs(directory, set_name)
    if not found:
        sys.exit(f"no quality-{set_name}.md under {directory}")
    meshes = [m for m in found[0][1] if all(m in t and method in t[m] for _, t in found)]
    print(f"set {set_name}, {len(found)} runs ({', '.join(n for n, _ in found)}); per cell: "
          "geometric mean [smallest, largest] and the runs' spread (the standard deviation "
          "of the logs, as a factor)\n")
    print("| mesh -> target | " + " | ".join(METRICS) + " |")
    print("|---" * (len(METRICS) + 1) + "|")
    factors = [[] for _ in METRICS]
    for m in meshes:
        row = []
        for i in range(len(METRICS)):
            values = [t[m][method][i] for _, t in found]
            mean, var = log_stats(values)
            factors[i].append(math.exp(math.sqrt(var)))
            row.append(f"{math.exp(mean):.4g} [{min(values):.4g}, {max(values):.4g}] "
                       f"x{math.exp(math.sqrt(var)):.2f}")
        cut = " (narrow cut)" if m in NARROW else ""
        print(f"| {m}{cut} | " + " | ".join(row) + " |")
    print("| median spread | " + " | ".join(f"x{statistics.median(f):.2f}" for f in factors)
          + " |")


def main():
    args = sys.argv[1:]
    options = {"--qem": None, "--method": "fast"}
    for flag in list(options):
        if flag in args:
            i = args.index(flag)
            if len(args) < i + 2:
                sys.exit(__doc__)
            options[flag] = args[i + 1]
            del args[i:i + 2]
    if len(args) == 2:
        spread_table(args[0], args[1], options["--method"])
        return
    if len(args) != 3:
        sys.exit(__doc__)
    set_name, old_dir, new_dir = args
    method = options["--method"]
    qem_table = options["--qem"] or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "results", f"quality-{set_name}.md")
    old_runs, new_runs = runs(old_dir, set_name), runs(new_dir, set_name)
    if not old_runs or not new_runs:
        sys.exit(f"no quality-{set_name}.md under {old_dir} or {new_dir}")
    qem = {m: rows["qem"] for m, rows in read(qem_table).items() if "qem" in rows}
    meshes = [m for m in new_runs[0][1]
              if all(m in t and method in t[m] for _, t in old_runs + new_runs)]
    if not meshes:
        sys.exit("no mesh with " + method + " in every run")
    print(f"set {set_name}: {len(meshes)} meshes, {len(old_runs)} old runs "
          f"({', '.join(n for n, _ in old_runs)}), {len(new_runs)} new runs "
          f"({', '.join(n for n, _ in new_runs)})")
    status = 0
    cells = {}
    for m in meshes:
        for i in range(len(METRICS)):
            o = log_stats([t[m][method][i] for _, t in old_runs])
            n = log_stats([t[m][method][i] for _, t in new_runs])
            cells[(m, i)] = (o, n)
    for i, name in enumerate(METRICS):
        diffs, var = [], 0.0
        for m in meshes:
            (om, ov), (nm, nv) = cells[(m, i)]
            if math.isnan(om) or math.isnan(nm):
                continue
            diffs.append(nm - om)
            # A side of one run has no spread of its own: it is taken as the other's.
            ov_, nv_ = (ov if len(old_runs) > 1 else nv), (nv if len(new_runs) > 1 else ov)
            var += ov_ / len(old_runs) + nv_ / len(new_runs)
        if not diffs:
            continue
        g = math.exp(sum(diffs) / len(diffs))
        half = 1.96 * math.sqrt(var) / len(diffs)
        flag = "" if g <= 1.03 else "  ABOVE 1.03"
        status |= g > 1.03
        print(f"  {name:10s} geometric mean new/old {g:.3f}  "
              f"(95 %: {math.exp(math.log(g) - half):.3f} to {math.exp(math.log(g) + half):.3f})"
              f"{flag}")
    for m in meshes:
        for i, name in enumerate(METRICS):
            (om, ov), (nm, nv) = cells[(m, i)]
            if math.isnan(om) or math.isnan(nm):
                continue
            a, b = math.exp(om), math.exp(nm)
            cut = " (narrow cut)" if i < 2 and m in NARROW else ""
            spread = (f"runs' spread x{math.exp(math.sqrt(ov)):.2f} / "
                      f"x{math.exp(math.sqrt(nv)):.2f}")
            if abs(b / a - 1) > 0.10:
                print(f"  moved > 10 %: {m} {name} {a:.4g} -> {b:.4g} "
                      f"({100 * (b / a - 1):+.0f} %; {spread}){cut}")
            q = qem.get(m, [math.inf] * 5)[i]
            if a < q and not b < q:
                print(f"  won cell lost: {m} {name} {b:.4g} against QEM's {q:.4g} "
                      f"(the means of the runs; {spread}){cut}")
                status = 1
    sys.exit(status)


if __name__ == "__main__":
    main()
