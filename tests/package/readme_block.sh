#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Prints a code block of the README, the lines between the first ```LANG after the line
# MARKER and the next ```; fails naming what is missing:
#   readme_block.sh README MARKER LANG
set -euo pipefail
README=$1 MARKER=$2 LANG_TAG=$3
grep -qxF "$MARKER" "$README" || { echo "$README: no line '$MARKER'" >&2; exit 1; }
block=$(awk -v marker="$MARKER" -v open="\`\`\`$LANG_TAG" '
  $0 == marker { found = 1; next }
  found && !inside && $0 == open { inside = 1; next }
  inside && /^```$/ { exit }
  inside { print }' "$README")
[ -n "$block" ] || { echo "$README: no \`\`\`$LANG_TAG block after '$MARKER'" >&2; exit 1; }
printf '%s\n' "$block"
