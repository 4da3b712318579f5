#!/usr/bin/env bash
# The README's library example is tests/package/main.cpp, which the package test builds
# against the installed package: the code block after the README's marker line must be
# the file, unchanged.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/../.." && pwd)
MARKER='<!-- tests/package/main.cpp, verbatim (tests/package/readme_example_test.sh) -->'
grep -qxF "$MARKER" "$SRC/README.md" || { echo "README.md: no line '$MARKER'" >&2; exit 1; }
# The lines between the first ```cpp after the marker and the next ```.
block=$(awk -v marker="$MARKER" '
  $0 == marker { found = 1; next }
  found && !inside && /^```cpp$/ { inside = 1; next }
  inside && /^```$/ { exit }
  inside { print }' "$SRC/README.md")
if ! diff -u --label README.md --label tests/package/main.cpp <(printf '%s\n' "$block") \
    "$SRC/tests/package/main.cpp"; then
  echo "README.md's library example differs from tests/package/main.cpp (above)" >&2
  exit 1
fi
echo "README.md shows tests/package/main.cpp verbatim"
