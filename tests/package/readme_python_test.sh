#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's Python quick start runs as written:
#   readme_python_test.sh PYTHON [SRC_DIR]
# takes the ```python block after the README's marker line and runs it with PYTHON in an
# empty directory where tests/ is the source's (the snippet reads tests/data/bunny.off, as
# from a checkout's top directory). The caller decides where `import specsimp` comes from
# (ctest: PYTHONPATH=BUILD/python; pip_install_test.sh: the installed package).
set -euo pipefail
PY=$1
SRC=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
MARKER='<!-- the Python quick start, run as written by tests/package/readme_python_test.sh -->'
block=$(bash "$SRC/tests/package/readme_block.sh" "$SRC/README.md" "$MARKER" python)
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT
ln -s "$SRC/tests" "$run/tests"
(cd "$run" && printf '%s\n' "$block" | "$PY" -) ||
  { echo "README.md's Python quick start failed (above)" >&2; exit 1; }
echo "README.md's Python quick start runs ($(printf '%s\n' "$block" | wc -l) lines)"
