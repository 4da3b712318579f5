#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The table at the top of bench/results/speed.md: wall / CPU seconds and peak memory of
# `simplify MESH -o OUT --target N --quiet --no-eval` (reading and writing included) for
# a previous CLI, this one and this one's --method qem, ROUNDS interleaved rounds
# (previous, this, QEM per case, then the next case), /usr/bin/time -v. Prints Markdown
# rows; run it on an idle machine.
#   bench/speed_table.sh PREVIOUS_CLI THIS_CLI [MESH_DIR]
#   env: CASES="bunny.off:600 camel.off:800 falcon_statue.obj:2000 armadillo.off:3000"
#        ROUNDS=2
# A CLI may be a wrapper script (e.g. one that sets LD_LIBRARY_PATH for an old build).
set -euo pipefail
PREV=$1 THIS=$2 DIR=${3:-$(dirname "$0")/../../shared/meshes}
CASES=${CASES:-"bunny.off:600 camel.off:800 falcon_statue.obj:2000 armadillo.off:3000"}
ROUNDS=${ROUNDS:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
for round in $(seq "$ROUNDS"); do
  for c in $CASES; do
    mesh=${c%%:*} target=${c##*:} name=${mesh%.*}
    for side in previous this qem; do
      cli=$THIS extra=()
      [ $side = previous ] && cli=$PREV
      [ $side = qem ] && extra=(--method qem)
      /usr/bin/time -v -o "$work/$name.$side.$round.time" "$cli" simplify "$DIR/$mesh" \
        -o "$work/out.off" --target "$target" --quiet --no-eval "${extra[@]}" >/dev/null
    done
  done
done
/usr/bin/python3 - "$here" "$work" "$ROUNDS" $CASES <<'EOF'
import sys
sys.path.insert(0, sys.argv[1])
import gnu_time
work, rounds, cases = sys.argv[2], int(sys.argv[3]), sys.argv[4:]
print("| mesh -> target | previous: wall, CPU s | this build: wall, CPU s | QEM: wall s "
      "| this build / QEM | peak MB (this, QEM) |")
print("|---|---|---|---|---|---|")
for c in cases:
    mesh, target = c.split(":")
    name = mesh.rsplit(".", 1)[0]
    runs = {side: [gnu_time.read(f"{work}/{name}.{side}.{r}.time") for r in range(1, rounds + 1)]
            for side in ("previous", "this", "qem")}
    pair = lambda side: "; ".join(f"{w:.2f}, {u:.2f}" for w, u, _ in runs[side])
    mean = lambda side: sum(w for w, _, _ in runs[side]) / rounds
    peak = lambda side: max(kb for _, _, kb in runs[side]) / 1024
    print(f"| {name} -> {int(target):,} | {pair('previous')} | {pair('this')} | "
          + "; ".join(f"{w:.2f}" for w, _, _ in runs["qem"])
          + f" | {mean('this') / mean('qem'):.1f}x | {peak('this'):.0f}, {peak('qem'):.0f} |")
EOF
