#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 5 scaling series: one mesh Loop-subdivided 0, 1, 2, ... times, each simplified by
# the fast engine to the same fraction of its vertices; wall time, CPU time and peak
# memory of the `specsimp simplify` process, per removed and per input vertex. Appends
# to bench/results/scaling.md.
#   usage: bench/scaling.sh [BUILD] [MESHDIR] [WORK_DIR]
#   env:   MESH=armadillo.off  ITERATIONS="0 1 2"  RATIO=0.025  THREADS=0 (all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MESHES="${2:-../shared/meshes}"
WORK="${3:-/tmp/specsimp-large}"
MESH="${MESH:-armadillo.off}"
ITERATIONS="${ITERATIONS:-0 1 2}"
RATIO="${RATIO:-0.025}"
THREADS="${THREADS:-0}"
mkdir -p "$WORK"
rows=()
for it in $ITERATIONS; do
  name="${MESH%.*}_loop$it"
  if [ "$it" = 0 ]; then
    input="$MESHES/$MESH"
  else
    input="$WORK/$name.ply"
    [ -f "$input" ] || "$BUILD/bench/subdivide" "$MESHES/$MESH" "$input" "$it" >&2
  fi
  /usr/bin/time -v "$BUILD/specsimp" simplify "$input" --ratio "$RATIO" -o "$WORK/$name-scaled.ply" \
    --threads "$THREADS" --no-eval -q --report "$WORK/$name-scaled.json" 2> "$WORK/$name-scaled.time"
  rows+=("$WORK/$name-scaled.json:$WORK/$name-scaled.time")
done
/usr/bin/python3 - "$BUILD" "$MESH" "$RATIO" "${rows[@]}" <<'PY'
import json, sys, datetime, platform, os
sys.path.insert(0, "bench")
import gnu_time
build, mesh, ratio, *rows = sys.argv[1:]
lines = [
    f"## {datetime.date.today()}: {mesh}, Loop-subdivided, each to {ratio} of its vertices",
    "",
    f"Machine: {platform.machine()}, {os.cpu_count()} cores, {platform.system()} {platform.release()}.  ",
    f"Command: `bench/scaling.sh {build}` (MESH={mesh} RATIO={ratio}).",
    "",
    "| input vertices | output vertices | wall s | CPU s | peak MB | CPU ms per removed vertex | peak KB per input vertex |",
    "|---|---|---|---|---|---|---|",
]
for row in rows:
    report, timefile = row.split(":")
    r = json.load(open(report))
    wall, cpu, rss = gnu_time.read(timefile)
    n, m = r["input_vertices"], r["output_vertices"]
    lines.append(f"| {n} | {m} | {wall:.1f} | {cpu:.1f} | {rss / 1024:.0f} | "
                 f"{1000 * cpu / (n - m):.3f} | {rss / n:.2f} |")
lines.append("")
path = "bench/results/scaling.md"
if not os.path.exists(path):
    open(path, "w").write("# Scaling of the fast engine with mesh size (issue 5)\n\n")
with open(path, "a") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
