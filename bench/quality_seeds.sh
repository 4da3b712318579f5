#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# bench/quality.sh once per --key-seed: one run of the greedy engine is one trajectory,
# and keys moved by 1e-5 (relative) move single cells by tens of percent
# (bench/results/rule-noise.md); bench/quality_ensemble.py compares two such ensembles.
#   usage: bench/quality_seeds.sh BUILD MESHDIR WORK OUT
#   env:   SETS="small thesis real"  SEEDS="0 1 2 3 4" (0: the keys as they are)
#          METHODS=fast  and quality.sh's CASES
# Writes OUT/SEED/quality-SET.md for every seed and set; WORK/SEED holds each run's
# outputs, WORK/inputs the inputs the sets build (made once, shared by the seeds).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 4 ] || { sed -n 6,10p "$0" >&2; exit 2; }
BUILD="$1"; MESHES="$2"; WORK="$3"; OUT="$4"
SETS="${SETS:-small thesis real}"
SEEDS="${SEEDS:-0 1 2 3 4}"
export METHODS="${METHODS:-fast}"
mkdir -p "$WORK/inputs"
for seed in $SEEDS; do
  mkdir -p "$WORK/$seed" "$OUT/$seed"
  [ -e "$WORK/$seed/inputs" ] || ln -s "$(cd "$WORK/inputs" && pwd)" "$WORK/$seed/inputs"
  for set in $SETS; do
    echo "== seed $seed, set $set" >&2
    KEY_SEED="$seed" SET="$set" TABLE="$OUT/$seed/quality-$set.md" \
      bench/quality.sh "$BUILD" "$MESHES" "$WORK/$seed" > "$WORK/$seed/$set.log" 2>&1 ||
      { echo "quality.sh failed: $WORK/$seed/$set.log" >&2; exit 1; }
  done
done
