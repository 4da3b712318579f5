#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Overhead of the Python module over the C++ call it wraps, on one simplification.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py \
        [--mesh /work/shared/meshes/armadillo.off] [--target 3000] [--cli build/specsimp] \
        [--out bench/results/python.md]

Runs specsimp.simplify() once (evaluate=False) and the CLI once with the same options
(--no-eval), and reports, for each, the library's own simplify() time
(report["seconds"]["library_total"]) against the front end's wall time around it:
Python from calling simplify() to its return (array checks and conversion, the input
preparation the CLI makes too, the GIL and progress round trips, the results' arrays
and scipy matrices); the CLI from start to exit (reading, preparation, writing). The
Python overhead is (call - library) / library. Appends a dated section to --out.
"""

import argparse
import datetime
import json
import os
import platform
import subprocess
import tempfile
import time

import specsimp


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default="/work/shared/meshes/armadillo.off")
    ap.add_argument("--target", type=int, default=3000)
    ap.add_argument("--cli", default="build/specsimp")
    ap.add_argument("--out", default="bench/results/python.md")
    args = ap.parse_args()

    V, F = specsimp.read_mesh(args.mesh)
    t0 = time.perf_counter()
    r = specsimp.simplify(V, F, target=args.target, evaluate=False)
    py_call = time.perf_counter() - t0
    py_lib = r.report["seconds"]["library_total"]

    with tempfile.TemporaryDirectory() as tmp:
        rep = os.path.join(tmp, "r.json")
        t0 = time.perf_counter()
        subprocess.run([args.cli, "simplify", args.mesh, "-o", os.path.join(tmp, "o.off"),
                        "--target", str(args.target), "--no-eval", "--report", rep, "-q"],
                       check=True)
        cli_wall = time.perf_counter() - t0
        cli_lib = json.load(open(rep))["seconds"]["library_total"]

    overhead = (py_call - py_lib) / py_lib
    name = os.path.basename(args.mesh)
    lines = [
        f"## {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, "
        f"{name} {V.shape[0]} -> {args.target}",
        "",
        f"Machine: {cpu_model()}, {os.cpu_count()} cores, {platform.system()} "
        f"{platform.release()}, Python {platform.python_version()}; load average "
        f"{os.getloadavg()[0]:.2f} at the end (one run each, not averaged).",
        "",
        "| front end | library simplify() s | front-end wall s | overhead |",
        "|---|---|---|---|",
        f"| Python `specsimp.simplify()` | {py_lib:.3f} | {py_call:.3f} (the call) | "
        f"{100 * overhead:+.2f} % |",
        f"| CLI `specsimp simplify --no-eval` | {cli_lib:.3f} | {cli_wall:.3f} (the process, "
        f"with reading and writing) | {100 * (cli_wall - cli_lib) / cli_lib:+.2f} % |",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    new = not os.path.exists(args.out)
    with open(args.out, "a") as out:
        if new:
            out.write("# Python module overhead (bench/python_overhead.py)\n\n"
                      "The Python call against the library's own simplify() time it "
                      "contains; the CLI's for comparison.\n\n")
        out.write(text + "\n")


if __name__ == "__main__":
    main()
