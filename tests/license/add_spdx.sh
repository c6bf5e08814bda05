#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Adds "SPDX-License-Identifier: Apache-2.0" to every source file that lacks it (the files
# tests/license/check_spdx.sh checks; tests/license/spdx_common.sh says which), as a comment
# in the file's own syntax:
#   C, C++, IDL               // SPDX-License-Identifier: Apache-2.0
#   CMake, shell, Python, TOML, scripts without an extension
#                             # SPDX-License-Identifier: Apache-2.0
#   XML                       <!-- SPDX-License-Identifier: Apache-2.0 -->
# at the top, except: after a "#!" line (and after a Python coding line that follows it),
# and after the <?xml ...?> declaration, which must stay first. Line endings (CRLF) are kept;
# the file is rewritten in place (same inode, mode and owner). Idempotent: a file that has the
# identifier in its first 5 lines is left alone, so a second run changes nothing. A file with
# another licence's SPDX identifier is left alone and reported (exit 1).
# Usage: tests/license/add_spdx.sh [--dry-run] [ROOT]   (default: this repository)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dry=0
if [ "${1:-}" = "--dry-run" ] || [ "${1:-}" = "-n" ]; then
  dry=1
  shift
fi
root=$(cd "${1:-$here/../..}" && pwd)
# shellcheck source=tests/license/spdx_common.sh
. "$here/spdx_common.sh"
cd "$root"

tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT

# insert FILE SYNTAX: writes FILE with the comment inserted.
insert() {
  local f=$1 syntax=$2 comment
  case "$syntax" in
    c) comment="// $SPDX_ID" ;;
    hash) comment="# $SPDX_ID" ;;
    xml) comment="<!-- $SPDX_ID -->" ;;
    *) echo "add_spdx: internal error: syntax '$syntax' for $f" >&2; return 1 ;;
  esac
  # awk decides where: after the shebang (+ a Python coding line), after the XML
  # declaration (which may span lines: up to the line holding "?>"), else before line 1.
  awk -v comment="$comment" -v syntax="$syntax" '
    function emit() { print comment (crlf ? "\r" : ""); done = 1 }
    NR == 1 {
      crlf = ($0 ~ /\r$/)
      if ($0 ~ /^#!/) { print; after_shebang = 1; next }
      if (syntax == "xml" && $0 ~ /^(\xef\xbb\xbf)?<\?xml/) {
        print
        if ($0 ~ /\?>/) emit(); else in_decl = 1
        next
      }
      emit()
      print
      next
    }
    in_decl { print; if ($0 ~ /\?>/) { in_decl = 0; emit() }; next }
    after_shebang && NR == 2 {
      after_shebang = 0
      if ($0 ~ /^#.*coding[:=]/) { print; emit(); next }
      emit()
      print
      next
    }
    { if (!done) emit(); print }
    END { if (!done) emit() }
  ' "$f" >"$tmp"
  cat "$tmp" >"$f"  # in place: keeps the inode, mode and owner
}

spdx_sources "$root"
added=0
other=()
for i in "${!SPDX_FILES[@]}"; do
  f=${SPDX_FILES[$i]}
  syntax=${SPDX_SYNTAXES[$i]}
  if spdx_has_id "$f"; then
    continue
  fi
  if [ -n "$SPDX_OTHER" ]; then
    other+=("$f: SPDX-License-Identifier:$SPDX_OTHER")
    continue
  fi
  if [ "$dry" -eq 1 ]; then
    echo "add_spdx: would add ($syntax) $f"
    added=$((added + 1))
    continue
  fi
  insert "$f" "$syntax"
  if ! spdx_has_id "$f"; then
    echo "add_spdx: FAIL: $f still lacks the identifier in its first $SPDX_LINES lines" >&2
    exit 1
  fi
  echo "add_spdx: added ($syntax) $f"
  added=$((added + 1))
done

verb=added
[ "$dry" -eq 1 ] && verb="would add"
echo "add_spdx: $verb the identifier to $added of ${#SPDX_FILES[@]} source files"
if [ ${#other[@]} -gt 0 ]; then
  echo "add_spdx: left alone, another licence's identifier:" >&2
  printf '  %s\n' "${other[@]}" >&2
  exit 1
fi
