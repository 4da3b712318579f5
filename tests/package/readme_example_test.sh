#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The README's library example is tests/package/main.cpp, which the package test builds
# against the installed package: the code block after the marker line of docs/library.md
# must be the file, unchanged.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
MARKER='<!-- tests/package/main.cpp, verbatim (tests/package/readme_example_test.sh) -->'
block=$(bash "$SRC/tests/package/readme_block.sh" "$SRC/docs/library.md" "$MARKER" cpp)
if ! diff -u --label docs/library.md --label tests/package/main.cpp <(printf '%s\n' "$block") \
    "$SRC/tests/package/main.cpp"; then
  echo "docs/library.md's library example differs from tests/package/main.cpp (above)" >&2
  exit 1
fi
echo "docs/library.md shows tests/package/main.cpp verbatim"
