# SPDX-License-Identifier: GPL-3.0-or-later
"""Reads the report of GNU time's -v option (/usr/bin/time -v), as written by
bench/large.sh and bench/scaling.sh."""
import re


def read(path):
    """(wall seconds, CPU seconds = user + system, peak resident set in KB)."""
    t = open(path).read()
    elapsed = re.search(r"Elapsed \(wall clock\) time.*: (.*)", t).group(1)
    wall = sum(float(p) * 60 ** i for i, p in enumerate(reversed(elapsed.split(":"))))
    cpu = sum(float(re.search(rf"{kind} time \(seconds\): ([\d.]+)", t).group(1))
              for kind in ("User", "System"))
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
    return wall, cpu, rss_kb
