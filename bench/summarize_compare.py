#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Summarises `specsimp compare` directories into one Markdown table.

usage: summarize_compare.py WORK_DIR[:WORK_DIR...] OUT.md "COMMAND" [TITLE]
Reads WORK_DIR/*/report.json (one per mesh) and writes, per mesh, one row per method
with both P kinds, plus which method is best on each metric (closest-point P, the one
every method has).

After "HKS err" (the single-source heat kernel signature's error) come the diagonal HKS
errors, one column "HKS diag t" per time of the reports' "hks_diag_err" (absent from
reports of specsimp before it, whose tables then have no such columns).
"""
import datetime
import json
import pathlib
import platform
import sys

METRICS = [("CL", "‖C‖_L"), ("CD", "‖C‖_D"), ("levd", "L_evd 1-15"),
           ("eig_rel_err_first", "err 1-15"), ("eig_rel_err_all", "err 1-100")]


def diag_times(report):
    """The times of the diagonal HKS errors of a report (its first evaluated method's)."""
    for m in report["methods"]:
        if "metrics" in m:
            return [h["t"] for h in m["metrics"]["closest"].get("hks_diag_err", [])]
    return []


def diag_errors(e, times):
    """{t: err} of one evaluation's diagonal HKS errors at the given times."""
    have = {h["t"]: h["err"] for h in e.get("hks_diag_err", [])}
    return [have.get(t) for t in times]


def machine():
    model = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit("usage: summarize_compare.py WORK_DIR OUT.md COMMAND [TITLE]")
    out, command = pathlib.Path(sys.argv[2]), sys.argv[3]
    # WORK_DIR may be a colon-separated list: a later directory's method replaces an
    # earlier one of the same name for the same mesh (re-runs of one method).
    merged = {}
    for work in sys.argv[1].split(":"):
        for path in pathlib.Path(work).glob("*/report.json"):
            r = json.load(open(path))
            name = path.parent.name  # the compare directory: mesh and target
            if name not in merged:
                merged[name] = r
                continue
            names = [m["name"] for m in r["methods"]]
            keep = [m for m in merged[name]["methods"] if m["name"] not in names]
            merged[name]["methods"] = keep + r["methods"]
    order = ["fast", "exact", "partition", "qem", "lowpass", "uniform"]
    for r in merged.values():
        r["methods"].sort(key=lambda m: order.index(m["name"]) if m["name"] in order else 99)
    reports = sorted(merged.values(), key=lambda r: r["input"]["vertices"])
    title = sys.argv[4] if len(sys.argv) > 4 else "Thesis comparison table"
    lines = [f"# {title} ({datetime.date.today().isoformat()})", "",
             f"Machine: {machine()}.  ", f"Command: `{command}`.", "",
             "Per mesh and method: output vertices, wall time, CPU time and peak memory of the "
             "`specsimp simplify` child (CPU: user + system over all threads), then the metrics (k_eval 100, unit area) with the "
             "method's own P and with the closest-point P. Lower is better everywhere; the best "
             "closest-point value of each column is in bold.", ""]
    wins = {}
    for r in reports:
        name = pathlib.Path(r["input"]["file"]).stem
        times = diag_times(r)
        lines += [f"## {name}: {r['input']['vertices']} -> {r['target']} vertices", "",
                  "| method | vertices | wall s | cpu s | peak MB | P | " +
                  " | ".join(m[1] for m in METRICS) + " | HKS err |" +
                  "".join(f" HKS diag {t:g} |" for t in times),
                  "|---" * (7 + len(METRICS) + len(times)) + "|"]
        best_diag = {}  # t: (err, method), closest-point P
        for m in r["methods"]:
            if "metrics" in m:
                for t, v in zip(times, diag_errors(m["metrics"]["closest"], times)):
                    if v is not None and (t not in best_diag or v < best_diag[t][0]):
                        best_diag[t] = (v, m["name"])

        def diag_cells(m, kind):
            cells = []
            for t, v in zip(times, diag_errors(m["metrics"][kind], times)):
                text = "" if v is None else f"{v:.3g}"
                if v is not None and kind == "closest" and best_diag[t][1] == m["name"]:
                    text = f"**{text}**"
                cells.append(f" {text} |")
            return "".join(cells)

        best = {}
        for m in r["methods"]:
            if "metrics" in m:
                for k, _ in METRICS:
                    v = m["metrics"]["closest"][k]
                    if k not in best or v < best[k][0]:
                        best[k] = (v, m["name"])

        def cell(m, kind, k):
            # The best closest-point value of each column in bold.
            text = f"{m['metrics'][kind][k]:.4g}"
            return f"**{text}**" if kind == "closest" and best[k][1] == m["name"] else text

        for m in r["methods"]:
            if "metrics" not in m:
                lines.append(f"| {m['name']} | failed | {m['wall_seconds']:.2f} | "
                             f"{m.get('cpu_seconds', float('nan')):.2f} | "
                             f"{m['peak_mb']:.0f} | | " + " | " * len(METRICS) + m["message"] + " |" +
                             " |" * len(times))
                continue
            for kind in ("own", "closest"):
                e = m["metrics"][kind]
                lines.append(f"| {m['name']} | {m['vertices']} | {m['wall_seconds']:.2f} | "
                             f"{m.get('cpu_seconds', float('nan')):.2f} | "
                             f"{m['peak_mb']:.0f} | {kind} | " +
                             " | ".join(cell(m, kind, k) for k, _ in METRICS) +
                             f" | {m['hks_rel_err']:.3g} |" + diag_cells(m, kind))
        walls = {m["name"]: m["wall_seconds"] for m in r["methods"]}
        cpus = {m["name"]: m["cpu_seconds"] for m in r["methods"] if "cpu_seconds" in m}
        if "qem" in cpus and cpus["qem"] > 0:
            lines += ["", "CPU time relative to qem: " +
                      ", ".join(f"{n} {c / cpus['qem']:.1f}x" for n, c in cpus.items())]
        if "qem" in walls and walls["qem"] > 0:
            lines += ["", "Wall time relative to qem: " +
                      ", ".join(f"{n} {w / walls['qem']:.1f}x" for n, w in walls.items())]
        if "lowpass" in walls and "fast" in walls and walls["lowpass"] > 0:
            lines += ["", f"fast / lowpass wall time: {walls['fast'] / walls['lowpass']:.2f}"]
        lines += ["", "Best (closest-point P): " +
                  ", ".join(f"{label} {best[k][1]}" for k, label in METRICS if k in best), ""]
        if best_diag:
            lines += ["Best diagonal HKS (closest-point P): " +
                      ", ".join(f"t={t:g} {best_diag[t][1]}" for t in times if t in best_diag), ""]
        # compare's note on a near-repeated pair of input eigenvalues at the cut
        # (narrow_cut(), metrics.h); older reports have none.
        if r.get("cut_note"):
            lines += [f"Narrow cut: {r['cut_note']}.", ""]
        for k, _ in METRICS:
            if k in best:
                wins.setdefault(best[k][1], 0)
                wins[best[k][1]] += 1
    lines += ["## Wins over all meshes (closest-point P, 5 metrics per mesh)", "",
              ", ".join(f"{m}: {n}" for m, n in sorted(wins.items(), key=lambda x: -x[1])), ""]
    out.write_text("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
