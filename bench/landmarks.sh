#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Spectral quality with landmarks (--keep) against without: for each mesh and each count
# of landmarks (random vertices, a fixed seed per count), one `simplify --report` run,
# and a line of the report's metrics (bench/results/landmarks.md).
#   bench/landmarks.sh CLI [MESH_DIR]
set -euo pipefail
CLI=$1 DIR=${2:-$(dirname "$0")/../../shared/meshes}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| mesh -> target | method | landmarks | CL | CD | L_evd | eig. rel. err. 1-15 | 1-100 | kept in place |"
echo "|---|---|---|---|---|---|---|---|---|"
run_case() {  # mesh target method
  local mesh=$1 target=$2 method=$3 name n
  name=$(basename "${mesh%.*}")
  for count in 0 10 20 50; do
    local keep=()
    if [ "$count" -gt 0 ]; then
      "$CLI" info "$mesh" --json >"$work/info.json"
      n=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['vertices'])" "$work/info.json")
      python3 -c "import random,sys; random.seed(int(sys.argv[2]));
print('\n'.join(map(str, random.sample(range(int(sys.argv[1])), int(sys.argv[2])))))" \
        "$n" "$count" >"$work/keep.txt"
      keep=(--keep "$work/keep.txt" --keep-out "$work/kept.txt")
    fi
    "$CLI" simplify "$mesh" -o "$work/out.off" --target "$target" --method "$method" \
      --report "$work/report.json" --quiet "${keep[@]}"
    python3 - "$work" "$mesh" "$name" "$target" "$method" "$count" <<'PY'
import json, sys
work, mesh, name, target, method, count = sys.argv[1:]
r = json.load(open(f"{work}/report.json"))
m = r["metrics"]
def off(path):  # the vertices of an OFF file, as text (exact)
    t = open(path).read().split()
    return [tuple(t[4 + 3 * i: 7 + 3 * i]) for i in range(int(t[1]))]
in_place = "-"
if int(count):
    out = off(f"{work}/out.off")
    src = open(mesh).read().split() if mesh.endswith(".off") else None
    if src:
        n = int(src[1])
        V = [tuple(map(float, src[4 + 3 * i: 7 + 3 * i])) for i in range(n)]
        ok = all(tuple(map(float, out[o])) == V[i] for i, o in r["kept"])
        in_place = "yes" if ok else "NO"
print(f"| {name} -> {target} | {method} | {count} | {m['CL']:.4g} | {m['CD']:.4g} | "
      f"{m['levd']:.4g} | {m['eig_rel_err_first']:.4g} | {m['eig_rel_err_all']:.4g} | {in_place} |")
PY
  done
}
run_case "$DIR/bunny.off" 600 fast
run_case "$DIR/camel.off" 800 fast
run_case "$DIR/armadillo.off" 3000 fast
run_case "$DIR/bunny.off" 600 qem
