#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 5 scaling run: a large input (armadillo Loop-subdivided twice, ~800k vertices,
# the issue's example) simplified to 20,000 vertices by the fast engine; wall time and
# peak memory of the `specsimp simplify` process. Appends to bench/results/large.md.
#   usage: bench/large.sh [BUILD] [MESHDIR] [WORK_DIR]
#   env:   MESH=armadillo.off  ITERATIONS=2  TARGET=20000  THREADS=0 (all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MESHES="${2:-../shared/meshes}"
WORK="${3:-/tmp/specsimp-large}"
MESH="${MESH:-armadillo.off}"
ITERATIONS="${ITERATIONS:-2}"
TARGET="${TARGET:-20000}"
THREADS="${THREADS:-0}"
mkdir -p "$WORK"
name="${MESH%.*}_loop${ITERATIONS}"
input="$WORK/$name.ply"
[ -f "$input" ] || "$BUILD/bench/subdivide" "$MESHES/$MESH" "$input" "$ITERATIONS" >&2
/usr/bin/time -v "$BUILD/specsimp" simplify "$input" --target "$TARGET" -o "$WORK/$name-out.ply" \
  --threads "$THREADS" --no-eval --report "$WORK/$name.json" 2> "$WORK/$name.time"
/usr/bin/python3 - "$WORK/$name.json" "$WORK/$name.time" "$BUILD" "$MESH" "$ITERATIONS" "$TARGET" <<'PY'
import json, sys, datetime, platform, os
sys.path.insert(0, "bench")
import gnu_time
report, timefile, build, mesh, it, target = sys.argv[1:]
r = json.load(open(report))
secs, cpu_s, rss_kb = gnu_time.read(timefile)
rss = rss_kb / 1024
cpu = os.cpu_count()
lines = [
    f"## {datetime.date.today()}: {mesh} Loop x{it} ({r['input_vertices']} vertices) -> {target}",
    "",
    f"Machine: {platform.processor() or platform.machine()}, {cpu} cores, {platform.system()} {platform.release()}.  ",
    f"Command: `bench/large.sh {build}` (MESH={mesh} ITERATIONS={it} TARGET={target}).",
    "",
    "| output vertices | wall s | CPU s | peak MB | library s (partition / simplify) | levels (parts, batches) | eigensolves |",
    "|---|---|---|---|---|---|---|",
    f"| {r['output_vertices']} | {secs:.1f} | {cpu_s:.1f} | {rss:.0f} | "
    f"{r['seconds']['partition']:.1f} / {r['seconds']['simplify']:.1f} | "
    + ", ".join(f"({l['partitions']}, {l['batches']})" for l in r["levels"])
    + f" | {r['eigensolves']} |",
    "",
]
with open("bench/results/large.md", "a") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
