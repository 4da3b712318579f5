#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Meshes of several components (the kind issue 15 item 3 is about): the real quality
# table's two (many_s1 = many.off, multi) and six held-out ones, bench/make_many.py with
# other seeds, main meshes and parts (floating apart from the main mesh); then four of
# parts stuck into the main mesh (inter_*, bench/make_interpenetrating.py: the kind of a
# character model with eyes, clothes and accessories). Each case: `specsimp simplify
# --no-eval`, then `specsimp eval` (closest-point P, k 100, unit area), one line of
# metrics per case.
#   usage: bench/heldout_components.sh [BUILD] [MESHDIR] [WORK_DIR] [simplify options...]
#   env:   ONLY=PREFIX runs the cases whose name starts with it (e.g. ONLY=inter_)
# e.g. bench/heldout_components.sh build ../shared/meshes /tmp/heldout --method qem --no-surface-check
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MESHES="$(cd "${2:-../shared/meshes}" && pwd)"
WORK="${3:-/tmp/specsimp-heldout}"
shift $(($# < 3 ? $# : 3))
mkdir -p "$WORK/inputs" "$WORK/out"
# name  main mesh  part mesh  parts  seed  target
CASES="many_s2 camel.off sphere.obj 43 2 2000
many_s1 camel.off sphere.obj 43 1 2000
many_b5 bunny.off sphere.obj 25 5 1000
many_t teddy.off tiny_torus.obj 30 4 800
many_lb lion.off bunny.off 20 3 3000
multi - - - - 2000
u1 bunny.off sphere.obj 8 9 800
u2 bunny.off tiny_torus.obj 10 6 600
inter_c camel.off sphere.obj 43 3 3600
inter_b bunny.off sphere.obj 25 5 1500
inter_l lion.off bunny.off 15 7 3000
inter_t teddy.off tiny_torus.obj 30 4 1000"
echo "$CASES" | while read -r name main part n seed target; do
  [ -z "${ONLY:-}" ] || [ "${name#"$ONLY"}" != "$name" ] || continue
  in="$WORK/inputs/$name.off"
  if [ ! -f "$in" ]; then
    if [ "$name" = multi ]; then
      /usr/bin/python3 bench/make_multi.py "$in" "$MESHES/bunny.off" "$MESHES/cactus.obj" \
        "$MESHES/camel.off" "$MESHES/teddy.off" "$MESHES/lion.off"
    elif [ "${name#inter_}" != "$name" ]; then
      /usr/bin/python3 bench/make_interpenetrating.py "$in" "$MESHES/$main" "$MESHES/$part" "$n" "$seed"
    else
      /usr/bin/python3 bench/make_many.py "$in" "$MESHES/$main" "$MESHES/$part" "$n" "$seed"
    fi
  fi
  out="$WORK/out/${name}_$target.off"
  start=$(date +%s.%N)
  "$BUILD/specsimp" simplify "$in" -o "$out" --target "$target" --quiet --no-eval "$@"
  end=$(date +%s.%N)
  "$BUILD/specsimp" eval "$in" "$out" --json |
    /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print("%-14s %6.2f s  CL %7.3f  CD %6.3f  L_evd 1-15 %.3g  err 1-15 %.4g  err 1-100 %.4g" % (
    sys.argv[1], float(sys.argv[3]) - float(sys.argv[2]), d["CL"], d["CD"], d["levd"], d["eig_rel_err_first"],
    d["eig_rel_err_all"]))' "${name}_$target" "$start" "$end"
done
