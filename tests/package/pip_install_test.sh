#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Python package as a pip user installs it (CTest python_pip_install, part of make test):
#   pip_install_test.sh WORK_DIR [CLI]
# copies the source (git's files, or the tree without build directories) to WORK_DIR/src,
# makes a virtual environment with /usr/bin/python3 -m venv --system-site-packages (numpy,
# scipy, pytest from Debian), runs `pip install --no-build-isolation --no-index` on the copy
# and `python3 -m build --wheel --no-isolation` (make wheel), checks the wheel's content and
# that the module and libspecsimp load from the environment, then runs the pytest
# suite (tests/python) and the README's Python snippet from a directory outside the source,
# without PYTHONPATH or LD_LIBRARY_PATH. CLI (optional) enables the byte comparisons with
# the command-line tool. WORK_DIR/cmake, the CMake build directory, is kept: a second run
# rebuilds only what changed.
set -euo pipefail

SRC=$(cd "$(dirname "$0")/../.." && pwd)
WORK=$1
CLI=${2:-}
PY=/usr/bin/python3

fail() {
  echo "pip install test: $*" >&2
  exit 1
}

rm -rf "$WORK/src" "$WORK/venv" "$WORK/run"
mkdir -p "$WORK/src" "$WORK/run"
# A clean copy, modification times kept (so that WORK_DIR/cmake rebuilds only what changed).
if git -C "$SRC" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  (cd "$SRC" && git ls-files -z --cached --others --exclude-standard |
    tar --null --ignore-failed-read -T - -cf -) | tar -xf - -C "$WORK/src"
else
  (cd "$SRC" && tar --exclude='./build*' --exclude=./web/node_modules -cf - .) | tar -xf - -C "$WORK/src"
fi

"$PY" -m venv --system-site-packages "$WORK/venv"
VPY=$WORK/venv/bin/python
unset PYTHONPATH LD_LIBRARY_PATH MAKEFLAGS MAKELEVEL MFLAGS
# One CMake build directory for pip and build (setup.py), so the second build is incremental.
export SPECSIMP_WHEEL_BUILD_DIR=$WORK/cmake CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-2}
"$VPY" -m pip install --no-build-isolation --no-index "$WORK/src" >"$WORK/pip.txt" 2>&1 ||
  fail "pip install exited with $? ($WORK/pip.txt: $(tail -n 3 "$WORK/pip.txt"))"

# `python3 -m build --wheel` (make wheel) from the same CMake build: the wheel holds the
# module and libspecsimp, the module's RUNPATH is $ORIGIN.
"$VPY" -m build --wheel --no-isolation --outdir "$WORK/dist" "$WORK/src" >"$WORK/build.txt" 2>&1 ||
  fail "python3 -m build --wheel exited with $? ($WORK/build.txt: $(tail -n 3 "$WORK/build.txt"))"
"$VPY" - "$WORK"/dist/specsimp-*.whl <<'PYEOF' || fail "the wheel lacks the module or the library"
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
for want in ("specsimp/__init__.py", "specsimp/_specsimp.", "specsimp/libspecsimp.so."):
    assert any(n.startswith(want) for n in names), (want, names)
print("wheel:", sys.argv[1].rsplit("/", 1)[-1], len(names), "files")
PYEOF

cd "$WORK/run"
site=$("$VPY" -c 'import sysconfig; print(sysconfig.get_path("platlib"))')
runpath=$(readelf -d "$site"/specsimp/_specsimp*.so | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')
[ "$runpath" = '$ORIGIN' ] || fail "the installed module's RUNPATH is '$runpath', not \$ORIGIN"
loaded=$("$VPY" -c '
import specsimp
V, F = specsimp.read_mesh(__import__("sys").argv[1])
specsimp.simplify(V, F, target=100, evaluate=False)
print(specsimp.__file__)
print([l.split()[-1] for l in open("/proc/self/maps") if "libspecsimp.so" in l][0])' \
  "$WORK/src/tests/data/sphere.obj") || fail "the installed module does not run"
for path in $loaded; do
  case $path in
    "$site"/specsimp/*) ;;
    *) fail "loaded from outside the environment's $site/specsimp: $path" ;;
  esac
done
echo "module and library from $site/specsimp"

SPECSIMP_CLI=$CLI "$VPY" -m pytest -q -p no:cacheprovider "$WORK/src/tests/python" ||
  fail "pytest failed against the installed package"
bash "$WORK/src/tests/package/readme_python_test.sh" "$VPY" "$WORK/src" || fail "the README's Python snippet failed"
