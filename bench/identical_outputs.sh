#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Checks that two builds of the CLI write byte-identical outputs (mesh and P) for every
# method on the refactoring set of issue 14: bunny, camel, falcon_statue and sphere
# (the exact engine, minutes per large mesh, on bunny and sphere only).
#   bench/identical_outputs.sh OLD_CLI NEW_CLI [MESH_DIR]
# Prints one line per case and exits 1 when any output differs.
set -euo pipefail
OLD=$1 NEW=$2 DIR=${3:-$(dirname "$0")/../../shared/meshes}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
run_case() {  # mesh target method
  local mesh=$1 target=$2 method=$3 name
  name=$(basename "${mesh%.*}")-$method
  for side in old new; do
    local cli=$OLD
    [ $side = new ] && cli=$NEW
    "$cli" simplify "$mesh" -o "$work/$name-$side.off" --P "$work/$name-$side.mtx" \
      --target "$target" --method "$method" --no-eval --quiet >/dev/null 2>"$work/$name-$side.err" ||
      echo "failed: see $work/$name-$side.err" >&2
  done
  if cmp -s "$work/$name-old.off" "$work/$name-new.off" && cmp -s "$work/$name-old.mtx" "$work/$name-new.mtx"; then
    echo "identical  $name -> $target"
  else
    echo "DIFFERENT  $name -> $target"
    status=1
  fi
}
for m in fast qem lowpass uniform partition; do run_case "$DIR/bunny.off" 600 $m; done
for m in fast qem lowpass uniform partition; do run_case "$DIR/sphere.obj" 200 $m; done
for m in fast qem lowpass uniform; do run_case "$DIR/camel.off" 800 $m; done
for m in fast qem lowpass uniform; do run_case "$DIR/falcon_statue.obj" 2000 $m; done
exit $status
