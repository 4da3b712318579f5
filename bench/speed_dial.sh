#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# What the fast engine's time options buy and cost (bench/results/speed-dial.md): per case,
# the default, a few option sets that do less work per collapse, and QEM; wall and CPU
# seconds of `simplify --quiet --no-eval` (/usr/bin/time -v, one run each, run it on an
# idle machine) and the spectral metrics of `eval` (closest-point P, k_eval 100, unit
# area). Prints Markdown rows.
#   bench/speed_dial.sh CLI [MESH_DIR]
#   env: CASES="camel.off:800 stanford_bunny.obj:1000 armadillo.off:3000" (a mesh path
#          that starts with / is taken as it is, others in MESH_DIR)
#        SETS="label|options;label|options" (instead of the time options below; the
#          default's label is "default", its options empty)
set -euo pipefail
CLI=$1 DIR=${2:-$(dirname "$0")/../../shared/meshes}
CASES=${CASES:-"camel.off:800 stanford_bunny.obj:1000 armadillo.off:3000"}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# label|options (empty options: the default); each set in its own process
if [ -n "${SETS:-}" ]; then
  IFS=';' read -r -a SETS <<<"$SETS"
else
  SETS=(
    "default|"
    "placements 0.5|--placements 0.5"
    "refresh 0.5|--refresh 0.5"
    "margin 0|--placement-margin 0"
    "no local correction|--no-local-correction"
    "k 20|--k 20"
    "placements 0.5, refresh 0.5|--placements 0.5 --refresh 0.5"
    "qem|--method qem"
  )
fi
echo "| mesh -> target | options | wall s | CPU s | ‖C‖_L | ‖C‖_D | L_evd 1-15 | err 1-15 | err 1-100 |"
echo "|---|---|---|---|---|---|---|---|---|"
for c in $CASES; do
  mesh=${c%%:*} target=${c##*:}
  case $mesh in /*) path=$mesh ;; *) path=$DIR/$mesh ;; esac
  name=$(basename "${mesh%.*}")
  for s in "${SETS[@]}"; do
    label=${s%%|*} opts=${s#*|}
    # shellcheck disable=SC2086  # the options are words
    /usr/bin/time -v -o "$work/time" "$CLI" simplify "$path" -o "$work/out.off" \
      --target "$target" --quiet --no-eval $opts >/dev/null
    "$CLI" eval "$path" "$work/out.off" --json >"$work/eval.json"
    /usr/bin/python3 - "$here" "$work" "$name" "$target" "$label" <<'EOF'
import json, sys
sys.path.insert(0, sys.argv[1])
import gnu_time
work, name, target, label = sys.argv[2:]
wall, cpu, _ = gnu_time.read(f"{work}/time")
m = json.load(open(f"{work}/eval.json"))
print(f"| {name} -> {int(target):,} | {label} | {wall:.2f} | {cpu:.2f} | {m['CL']:.4g} | "
      f"{m['CD']:.4g} | {m['levd']:.3g} | {m['eig_rel_err_first']:.4g} | "
      f"{m['eig_rel_err_all']:.4g} |")
EOF
  done
done
