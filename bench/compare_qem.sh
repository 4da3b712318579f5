#!/usr/bin/env bash
# Issue 3/5 comparison: thesis engine (--method partition), fast engine (default) and
# CGAL Garland-Heckbert QEM on the same targets, all evaluated by `specsimp eval` with
# the closest-point P (k_eval 100). Writes bench/results/quality.md.
#   usage: bench/compare_qem.sh [BUILD] [MESHDIR]
set -euo pipefail
BUILD="${1:-build}"
MESHES="${2:-../shared/meshes}"
OUT="$BUILD/bench-out"
mkdir -p "$OUT" bench/results
CASES="${CASES:-bunny.off:600 teddy.off:1000 camel.off:800}"
ROWS="$OUT/rows.jsonl"
METHODS="${METHODS:-partition fast qem}"
# KEEP=1 keeps earlier rows; a re-run (mesh, method) replaces its older row.
[ "${KEEP:-0}" = 1 ] || : > "$ROWS"
for c in $CASES; do
  mesh="${c%%:*}"; target="${c##*:}"; name="${mesh%.*}"
  for method in $METHODS; do
    out="$OUT/${name}_${method}_${target}.obj"
    start=$(date +%s.%N)
    if [ "$method" = qem ]; then
      "$BUILD/bench/qem_baseline" "$MESHES/$mesh" "$out" "$target" > /dev/null
    else
      "$BUILD/specsimp" simplify "$MESHES/$mesh" -o "$out" --target "$target" --method "$method" --no-eval -q
    fi
    end=$(date +%s.%N)
    secs=$(/usr/bin/python3 -c "print($end - $start)")
    "$BUILD/specsimp" eval "$MESHES/$mesh" "$out" --json > "$OUT/eval.json"
    /usr/bin/python3 - "$OUT/eval.json" "$name" "$target" "$method" "$secs" >> "$ROWS" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(json.dumps({"mesh": sys.argv[2], "target": int(sys.argv[3]), "method": sys.argv[4],
                  "seconds": float(sys.argv[5]), "vertices": e["coarse_vertices"], "CL": e["CL"],
                  "CD": e["CD"], "levd15": e["levd15"], "err15": e["eig_rel_err_15"],
                  "err100": e["eig_rel_err_100"]}))
PY
    echo "done $name $method" >&2
  done
done
/usr/bin/python3 - "$ROWS" > bench/results/quality.md <<'PY'
import json, sys, subprocess, datetime, platform
latest = {}
for l in open(sys.argv[1]):
    r = json.loads(l)
    latest[(r["mesh"], r["method"])] = r
order = {"partition": 0, "fast": 1, "qem": 2}
meshes = []
for (m, _) in latest:
    if m not in meshes: meshes.append(m)
rows = sorted(latest.values(), key=lambda r: (meshes.index(r["mesh"]), order.get(r["method"], 9)))
cpu = next((l.split(":",1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
print("# Spectral quality: thesis engine vs fast engine vs QEM\n")
print(f"Run {datetime.date.today()} on {cpu}, {subprocess.getoutput('nproc')} cores, {platform.system()} {platform.release()}.")
print("Command: `bench/compare_qem.sh build ../shared/meshes`. Every output is evaluated by `specsimp eval FINE COARSE` "
      "(unit area, closest-point P for every method, k_eval 100). Wall time is the whole command (read, simplify, write); "
      "`partition` is the thesis engine (exact eigensolves), `fast` the default engine, `qem` CGAL 5.5 Garland-Heckbert plane quadrics.\n")
print("| mesh | target | method | vertices | wall s | L_evd 1-15 | mean rel. err 1-15 | mean rel. err 1-100 | ‖C‖_L | ‖C‖_D |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['mesh']} | {r['target']} | {r['method']} | {r['vertices']} | {r['seconds']:.2f} | {r['levd15']:.3g} | {r['err15']:.3g} | {r['err100']:.4f} | {r['CL']:.2f} | {r['CD']:.3f} |")
PY
cat bench/results/quality.md
