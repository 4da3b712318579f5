#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's command-line quick start runs as written:
#   readme_cli_test.sh BUILD_DIR
# takes the ```sh block after the README's marker line and runs it (every command must
# succeed) in an empty directory where build/ is BUILD_DIR and tests/ the source's, as
# from a checkout's top directory.
set -euo pipefail
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
MARKER='<!-- the CLI quick start, run as written by tests/package/readme_cli_test.sh -->'
block=$(bash "$SRC/tests/package/readme_block.sh" "$SRC/README.md" "$MARKER" sh)
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT
ln -s "$BUILD" "$run/build"
ln -s "$SRC/tests" "$run/tests"
(cd "$run" && printf '%s\n' "$block" | bash -euo pipefail >"$run/out.txt" 2>&1) ||
  { cat "$run/out.txt"; echo "README.md's CLI quick start failed (above)" >&2; exit 1; }
for f in bunny_600.obj P.mtx camelhead_10.ply bunny_qem.off cmp/report.md cmp/report.json; do
  [ -s "$run/$f" ] || { cat "$run/out.txt"; echo "the CLI quick start wrote no $f" >&2; exit 1; }
done
echo "README.md's CLI quick start runs ($(printf '%s\n' "$block" | grep -c '^build/') commands)"
