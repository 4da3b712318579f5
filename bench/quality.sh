#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 15: spectral quality of every method on the thesis set and on a "real-scan" set
# (large and partitioned, strong reductions, open boundaries and holes, several
# components), side by side (`specsimp compare`: each output evaluated like
# `specsimp eval`, unit area, k_eval 100, with the method's own P and the closest-point P).
#   usage: bench/quality.sh [BUILD] [MESHDIR] [WORK_DIR]
#   env:   SET=real|thesis|small|sweep|large  METHODS=fast,qem,lowpass  CASES="mesh:target ..." (overrides SET)
#          KEY_SEED=N (the fast method's --key-seed; 0: none)  TABLE=path (instead of the
#          default table; bench/quality_seeds.sh runs several seeds this way)
# Writes bench/results/quality-$SET.md (or $TABLE). The real set builds three inputs in WORK_DIR:
# armadillo Loop-subdivided once (build/bench/subdivide, ~200k vertices) and
# multi.off (bench/make_multi.py: bunny, cactus, camel, teddy and lion side by side) and
# many.off (bench/make_many.py: camel and 43 small ellipsoids, 44 components). The
# small set (one partition each: strong reductions, a sphere, whose eigenvalues repeat,
# and two components) builds pair.off (bunny and cactus).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MESHES="$(cd "${2:-../shared/meshes}" && pwd)"
WORK="${3:-/tmp/specsimp-quality}"
SET="${SET:-real}"
METHODS="${METHODS:-fast,qem,lowpass}"
KEY_SEED="${KEY_SEED:-0}"
TABLE="${TABLE:-bench/results/quality-$SET.md}"
mkdir -p "$WORK/inputs"
case "$SET" in
  real)
    [ -f "$WORK/inputs/armadillo_loop1.off" ] ||
      "$BUILD/bench/subdivide" "$MESHES/armadillo.off" "$WORK/inputs/armadillo_loop1.off" 1
    [ -f "$WORK/inputs/multi.off" ] ||
      /usr/bin/python3 bench/make_multi.py "$WORK/inputs/multi.off" "$MESHES/bunny.off" \
        "$MESHES/cactus.obj" "$MESHES/camel.off" "$MESHES/teddy.off" "$MESHES/lion.off"
    [ -f "$WORK/inputs/many.off" ] ||
      /usr/bin/python3 bench/make_many.py "$WORK/inputs/many.off" "$MESHES/camel.off" \
        "$MESHES/sphere.obj"
    DEFAULT_CASES="$MESHES/armadillo.off:1500 $MESHES/armadillo.off:3000
      $WORK/inputs/armadillo_loop1.off:5000 $MESHES/stanford_bunny.obj:1000
      $MESHES/beetle.off:1000 $MESHES/plane_holes.obj:500 $MESHES/camelhead.off:600
      $MESHES/cactus.obj:420 $WORK/inputs/multi.off:2000 $WORK/inputs/many.off:2000" ;;
  small)
    [ -f "$WORK/inputs/pair.off" ] ||
      /usr/bin/python3 bench/make_multi.py "$WORK/inputs/pair.off" "$MESHES/bunny.off" \
        "$MESHES/cactus.obj"
    DEFAULT_CASES="$MESHES/bunny.off:300 $MESHES/camel.off:400 $MESHES/teddy.off:500
      $MESHES/teddy.off:1000 $MESHES/lion.off:300 $MESHES/lion.off:600
      $MESHES/camelhead.off:1500 $MESHES/sphere.obj:200 $WORK/inputs/pair.off:800" ;;
  sweep)
    # Strong reductions of big meshes (1 %, 0.5 % and a 300-vertex output of 50k), where
    # functional-map pipelines take scans; a raw scan (holes, unreferenced vertices) and
    # an open mesh of many holes at 1 %.
    [ -f "$WORK/inputs/armadillo_loop1.off" ] ||
      "$BUILD/bench/subdivide" "$MESHES/armadillo.off" "$WORK/inputs/armadillo_loop1.off" 1
    DEFAULT_CASES="$MESHES/armadillo.off:500 $MESHES/armadillo.off:250 $MESHES/armadillo.off:300
      $WORK/inputs/armadillo_loop1.off:2000 $WORK/inputs/armadillo_loop1.off:1000
      $MESHES/stanford_bunny.obj:350 $MESHES/beetle.off:200" ;;
  large)
    # Strong reductions of inputs above one_partition_vertices (250,000): armadillo
    # Loop-subdivided twice (799,810 vertices) and stanford_bunny subdivided twice with
    # normal noise (556,051 vertices, five boundary loops: a dense raw scan's kind).
    # About 25 minutes with METHODS=fast,qem.
    [ -f "$WORK/inputs/armadillo_loop2.off" ] ||
      "$BUILD/bench/subdivide" "$MESHES/armadillo.off" "$WORK/inputs/armadillo_loop2.off" 2
    [ -f "$WORK/inputs/stanford_bunny_loop2.off" ] ||
      "$BUILD/bench/subdivide" "$MESHES/stanford_bunny.obj" "$WORK/inputs/stanford_bunny_loop2.off" 2
    [ -f "$WORK/inputs/stanford_bunny_loop2_noise.off" ] ||
      /usr/bin/python3 bench/make_variants.py noise "$WORK/inputs/stanford_bunny_loop2.off" \
        "$WORK/inputs/stanford_bunny_loop2_noise.off"
    DEFAULT_CASES="$WORK/inputs/armadillo_loop2.off:1000 $WORK/inputs/armadillo_loop2.off:2000
      $WORK/inputs/armadillo_loop2.off:3500 $WORK/inputs/stanford_bunny_loop2_noise.off:1000" ;;
  thesis)
    DEFAULT_CASES="$MESHES/bunny.off:600 $MESHES/camel.off:800 $MESHES/falcon_statue.obj:2000
      $MESHES/armadillo.off:3000" ;;
  *) echo "SET must be real, thesis, small, sweep or large" >&2; exit 2 ;;
esac
CASES="${CASES:-$DEFAULT_CASES}"
dirs=""
for c in $CASES; do
  mesh="${c%%:*}"; target="${c##*:}"; name="$(basename "${mesh%.*}")_$target"
  echo "== $name ($METHODS)" >&2
  "$BUILD/specsimp" compare "$mesh" --target "$target" --methods "$METHODS" \
    --key-seed "$KEY_SEED" --out "$WORK/$SET/$name" --no-plots --quiet || echo "   (exit $?)" >&2
done
seeded=""
[ "$KEY_SEED" = 0 ] || seeded="KEY_SEED=$KEY_SEED "
/usr/bin/python3 bench/summarize_compare.py "$WORK/$SET" "$TABLE" \
  "${seeded}SET=$SET METHODS=$METHODS bench/quality.sh $BUILD $MESHES" "Spectral quality ($SET set)"
