#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes param-study.md and one plot per numeric study from param-study.csv.

usage: param_study_report.py CSV OUT_DIR COMMAND
"""
import csv
import datetime
import os
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
PLOTS = HERE.parent / "scripts" / "specsimp_plots.py"


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def main():
    csv_path, out, command = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3]
    rows = list(csv.DictReader(open(csv_path)))
    studies = []
    for r in rows:
        if r["study"] not in studies:
            studies.append(r["study"])
    md = [f"# Parameter studies of the thesis method ({datetime.date.today().isoformat()})", "",
          f"Machine: {cpu()}, {os.cpu_count()} cores. Command: `{command}`.", "",
          "Each row is one `specsimp simplify --method partition` run; metrics with the "
          "method's own P, k_eval 100, unit area. Defaults: 17 partitions (one per 200 "
          "vertices), k 15, x 4 of n 20, all threads.", ""]
    for s in studies:
        sub = [r for r in rows if r["study"] == s]
        md += [f"## {s}", "", "| " + s + " | seconds | eigensolves | ‖C‖_L | ‖C‖_D | L_evd 1-15 "
               "| err 1-15 | err 1-100 |", "|---|---|---|---|---|---|---|---|"]
        for r in sub:
            md.append(f"| {r['value']} | {float(r['seconds']):.1f} | {r['eigensolves']} | "
                      f"{r['CL']} | {r['CD']} | {r['levd15']} | {r['err15']} | {r['err100']} |")
        md.append("")
        if all(r["value"].replace(".", "").isdigit() for r in sub) and len(sub) > 2:
            tmp = out / f"param-study-{s}.csv"
            with open(tmp, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow([s, "seconds", "levd15", "err15", "CL"])
                for r in sorted(sub, key=lambda r: float(r["value"])):
                    w.writerow([r["value"], r["seconds"], r["levd15"], r["err15"], r["CL"]])
            png = out / f"param-study-{s}.png"
            subprocess.run(["/usr/bin/python3", str(PLOTS), "--study", str(tmp), str(png),
                            "--x", s, "--y", "seconds,levd15,err15,CL"], check=True)
            tmp.unlink()
            md += [f"![{s}]({png.name})", ""]
    (out / "param-study.md").write_text("\n".join(md))
    print(f"wrote {out / 'param-study.md'}")


if __name__ == "__main__":
    main()
