#!/usr/bin/env bash
# Issue 5 speed comparison: the default fast engine against CGAL QEM on the large
# meshes, in one run on this machine. Writes bench/results/speed.md.
#   usage: bench/speed.sh [BUILD] [MESHDIR]
set -euo pipefail
BUILD="${1:-build}"
MESHES="${2:-../shared/meshes}"
OUT="$BUILD/bench-out"
mkdir -p "$OUT" bench/results
CASES="${CASES:-falcon_statue.obj:2000 armadillo.off:3000}"
ROWS="$OUT/speed.jsonl"
: > "$ROWS"
for c in $CASES; do
  mesh="${c%%:*}"; target="${c##*:}"; name="${mesh%.*}"
  for method in fast qem; do
    out="$OUT/${name}_${method}_${target}.obj"
    if [ "$method" = qem ]; then
      /usr/bin/time -f "%e %M" -o "$OUT/time.txt" "$BUILD/bench/qem_baseline" "$MESHES/$mesh" "$out" "$target" > "$OUT/inner.txt"
    else
      /usr/bin/time -f "%e %M" -o "$OUT/time.txt" "$BUILD/specsimp" simplify "$MESHES/$mesh" -o "$out" \
        --target "$target" --no-eval -q --report "$OUT/report.json"
      /usr/bin/python3 -c "import json;print(json.load(open('$OUT/report.json'))['seconds']['simplify'])" > "$OUT/inner.txt"
    fi
    "$BUILD/specsimp" eval "$MESHES/$mesh" "$out" --json > "$OUT/eval.json"
    /usr/bin/python3 - "$OUT" "$name" "$target" "$method" >> "$ROWS" <<'PY'
import json, sys
out, name, target, method = sys.argv[1:5]
wall, kb = open(f"{out}/time.txt").read().split()[-2:]
inner = float(open(f"{out}/inner.txt").read().strip())
e = json.load(open(f"{out}/eval.json"))
print(json.dumps({"mesh": name, "target": int(target), "method": method, "wall": float(wall),
                  "inner": inner, "peak_mb": int(kb) / 1024, "CL": e["CL"], "CD": e["CD"],
                  "levd15": e["levd15"], "err15": e["eig_rel_err_15"], "err100": e["eig_rel_err_100"],
                  "vertices": e["coarse_vertices"]}))
PY
    echo "done $name $method" >&2
  done
done
/usr/bin/python3 - "$ROWS" > bench/results/speed.md <<'PY'
import json, sys, subprocess, datetime, platform
rows = [json.loads(l) for l in open(sys.argv[1])]
cpu = next((l.split(":",1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
print("# Speed: fast engine vs QEM\n")
print(f"Run {datetime.date.today()} on {cpu}, {subprocess.getoutput('nproc')} cores, {platform.system()} {platform.release()}.")
print("Command: `bench/speed.sh build ../shared/meshes`. `wall` is the whole process (read, simplify, write), "
      "`core` the simplification alone (the library's own timer for specsimp, the edge_collapse call for CGAL QEM). "
      "Quality by `specsimp eval` with closest-point P, k_eval 100.\n")
print("| mesh | target | method | vertices | wall s | core s | peak MB | L_evd 1-15 | rel. err 1-15 | rel. err 1-100 | ‖C‖_L | ‖C‖_D |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['mesh']} | {r['target']} | {r['method']} | {r['vertices']} | {r['wall']:.2f} | {r['inner']:.2f} | {r['peak_mb']:.0f} | {r['levd15']:.3g} | {r['err15']:.3g} | {r['err100']:.4f} | {r['CL']:.2f} | {r['CD']:.3f} |")
PY
cat bench/results/speed.md
