#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Robustness table (issue 6): every mesh of MESHES (read in place, never copied) through
# `specsimp simplify` with each method, to RATIO of its vertices, each output checked by
# build/bench/check_output (validate(), no zero-area or flipped face, same components and
# boundary loops) and for the exact vertex count (or exit 3 with its reason).
#   bench/robustness.sh [BUILD_DIR] > bench/results/robustness.md
# Env: MESHES (../shared/meshes), RATIO (0.15), PARTITION_MAX (20000: the partition
# method is skipped above it, ~95 s for 3.5k vertices), TIMEOUT (600 s per run),
# METHODS ("fast partition"; e.g. "qem lowpass uniform"), THREADS (0: all cores),
# ONLY (a regular expression: only the meshes whose file name matches it).
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
MESHES=${MESHES:-/work/shared/meshes}
RATIO=${RATIO:-0.15}
PARTITION_MAX=${PARTITION_MAX:-20000}
TIMEOUT=${TIMEOUT:-600}
THREADS=${THREADS:-0}
ONLY=${ONLY:-.}
CLI=$BUILD/specsimp CHECK=$BUILD/bench/check_output
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "# Robustness of simplify on every mesh of $(basename "$MESHES")"
echo
echo "$(date -u +%F), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores;"
echo "target = round($RATIO x vertices); partition method only up to $PARTITION_MAX vertices; $TIMEOUT s limit per run; --threads $THREADS."
echo "check: validate(), zero-area faces, flipped faces (normal against the input surface), components and boundary loops (output/input)."
echo
echo "| mesh | input vertices | method | exit | seconds | output vertices | check | message |"
echo "|---|---|---|---|---|---|---|---|"
for mesh in "$MESHES"/*.off "$MESHES"/*.obj; do
  name=$(basename "$mesh")
  [[ $name =~ $ONLY ]] || continue
  n=$("$CLI" info "$mesh" --k 1 --json 2>/dev/null | grep -o '"vertices": [0-9]*' | grep -o '[0-9]*$')
  for method in ${METHODS:-fast partition}; do
    if [ -z "$n" ]; then
      msg=$("$CLI" info "$mesh" --k 1 2>&1 >/dev/null | head -1)
      echo "| $name | - | $method | 1 | - | - | - | ${msg//|/\\|} |"
      continue
    fi
    if [ "$method" = partition ] && [ "$n" -gt "$PARTITION_MAX" ]; then
      echo "| $name | $n | $method | - | - | - | - | skipped (above $PARTITION_MAX vertices) |"
      continue
    fi
    target=$(python3 -c "print(max(1, round($RATIO * $n)))")
    out="$tmp/out.obj"
    rm -f "$out"
    start=$(date +%s.%N)
    timeout "$TIMEOUT" "$CLI" simplify "$mesh" -o "$out" --target "$target" --method "$method" \
      --threads "$THREADS" -q --no-eval >"$tmp/stdout" 2>"$tmp/stderr"
    code=$?
    secs=$(python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')")
    msg=$(tr '\n' ' ' <"$tmp/stderr" | sed 's/specsimp: //g')
    [ $code -eq 124 ] && msg="timeout after $TIMEOUT s"
    if [ -f "$out" ]; then
      got=$(grep -c '^v ' "$out")
      check=$("$CHECK" "$mesh" "$out" 2>&1) && verdict=ok || verdict=FAIL
      [ "$code" -eq 0 ] && [ "$got" -ne "$target" ] && verdict="FAIL (count)"
      check="$verdict: $check"
    else
      got="-" check="no output"
    fi
    echo "| $name | $n | $method | $code | $secs | $got / $target | $check | ${msg//|/\\|} |"
  done
done
