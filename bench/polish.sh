#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The spectral polish (SimplifyOptions::polish) against the plain default on shared meshes
# (bench/results/polish.md): for each case, `simplify --quiet --no-eval` with `--polish 0` and
# `--polish STEPS`, wall seconds and peak memory (/usr/bin/time), then `specsimp eval`
# (closest-point P, unit area) at k 100, and ‖C‖_L, ‖C‖_D at k 50, 95 and 105.
#   usage: bench/polish.sh BUILD MESHDIR WORK [STEPS]     (STEPS: 30)
#   env:   CASES="bunny.off:600 ..." (MESH:TARGET)
# Prints one line per output: CASE d|p wall s, MB | ‖C‖_L / ‖C‖_D / L_evd 1-15 /
# error 1-15 / error 1-100 | diagonal HKS error t = 0.001 / 0.01 / 0.1, and the k lines.
set -euo pipefail
[ $# -ge 3 ] || { sed -n 7,10p "$0" >&2; exit 2; }
BUILD=$(cd "$1" && pwd); M=$(cd "$2" && pwd); W=$3; STEPS=${4:-30}
CLI="$BUILD/specsimp"
export LD_LIBRARY_PATH="$BUILD${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
CASES=${CASES:-"bunny.off:600 camel.off:800 cactus.obj:420 beetle.off:200 stanford_bunny.obj:350 armadillo.off:250 armadillo.off:500 armadillo.off:1000 falcon_statue.obj:2000"}
mkdir -p "$W"; cd "$W"
for c in $CASES; do
  m=${c%:*}; t=${c#*:}; n=${m%.*}_$t
  /usr/bin/time -f "%e %M" -o "$n.t0" "$CLI" simplify "$M/$m" -o "${n}_d.off" --target "$t" --quiet --no-eval --polish 0 2>/dev/null
  /usr/bin/time -f "%e %M" -o "$n.t1" "$CLI" simplify "$M/$m" -o "${n}_p.off" --target "$t" --quiet --no-eval --polish "$STEPS" 2>/dev/null
  for v in d p; do
    times=$(cat "$n.t$([ $v = d ] && echo 0 || echo 1)")
    "$CLI" eval "$M/$m" "${n}_$v.off" --json 2>/dev/null | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin); h = [x['err'] for x in d['hks_diag_err']]; t = '$times'.split()
print('$n $v wall %s s, %s MB | %.4g / %.4g / %.3g / %.4g / %.4g | hks %.3g / %.3g / %.3g' % (
    t[0], int(t[1]) // 1024, d['CL'], d['CD'], d['levd'], d['eig_rel_err_first'],
    d['eig_rel_err_all'], h[0], h[1], h[2]))"
    for kk in 50 95 105; do
      "$CLI" eval "$M/$m" "${n}_$v.off" --json --k $kk 2>/dev/null | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin); print('   k $kk: CL %.4g CD %.4g' % (d['CL'], d['CD']))"
    done
  done
done
