#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 5 speed comparison: the fast engine against the in-project qem and lowpass
# baselines on the large meshes, side by side in one run (`specsimp compare`, each
# method in its own process). Writes bench/results/speed.md.
#   usage: bench/speed.sh [BUILD] [MESHDIR] [WORK_DIR]
#   env:   CASES="falcon_statue.obj:2000 armadillo.off:3000"  METHODS=fast,qem,lowpass
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
MESHES="${2:-../shared/meshes}"
WORK="${3:-/tmp/specsimp-speed}"
CASES="${CASES:-falcon_statue.obj:2000 armadillo.off:3000}"
METHODS="${METHODS:-fast,qem,lowpass}"
rm -rf "$WORK"
mkdir -p "$WORK"
for c in $CASES; do
  mesh="${c%%:*}"; target="${c##*:}"; name="${mesh%.*}"
  echo "== $name -> $target ($METHODS)" >&2
  "$BUILD/specsimp" compare "$MESHES/$mesh" --target "$target" --methods "$METHODS" \
    --out "$WORK/$name" --no-plots --quiet || echo "   (exit $?)" >&2
done
/usr/bin/python3 bench/summarize_compare.py "$WORK" bench/results/speed.md \
  "bench/speed.sh $BUILD $MESHES (METHODS=$METHODS)" "Speed: fast engine vs qem and lowpass"
