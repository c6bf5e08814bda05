#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Licence check (ctest license_spdx): every source file carries
# "SPDX-License-Identifier: Apache-2.0" in its first 5 lines, and LICENSE is the Apache
# License 2.0. Which files are source files: tests/license/spdx_common.sh. Fails listing
# every file without the identifier (and any with another licence's identifier);
# tests/license/add_spdx.sh adds the missing ones.
# Usage: tests/license/check_spdx.sh [ROOT]   (default: this repository)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "${1:-$here/../..}" && pwd)
# shellcheck source=tests/license/spdx_common.sh
. "$here/spdx_common.sh"
cd "$root"

fail=0
# LICENSE: present and the Apache License 2.0 (its title and its version line).
if [ ! -f LICENSE ]; then
  echo "license_spdx: FAIL: $root/LICENSE is missing" >&2
  fail=1
elif ! head -n 5 LICENSE | grep -q 'Apache License' ||
     ! head -n 5 LICENSE | grep -q 'Version 2.0, January 2004' ||
     ! grep -q 'END OF TERMS AND CONDITIONS' LICENSE; then
  echo "license_spdx: FAIL: $root/LICENSE is not the Apache License 2.0 text" >&2
  fail=1
fi

missing=()
other=()
spdx_sources "$root"
checked=${#SPDX_FILES[@]}
for f in "${SPDX_FILES[@]}"; do
  if ! spdx_has_id "$f"; then
    if [ -n "$SPDX_OTHER" ]; then
      other+=("$f: SPDX-License-Identifier:$SPDX_OTHER")
    else
      missing+=("$f")
    fi
  fi
done

if [ "$checked" -eq 0 ]; then
  echo "license_spdx: FAIL: no source file found under $root" >&2
  exit 1
fi
if [ ${#other[@]} -gt 0 ]; then
  echo "license_spdx: FAIL: ${#other[@]} file(s) carry another licence's identifier:" >&2
  printf '  %s\n' "${other[@]}" >&2
  fail=1
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "license_spdx: FAIL: ${#missing[@]} of $checked source files lack" \
       "'$SPDX_ID' in their first $SPDX_LINES lines" \
       "(tests/license/add_spdx.sh adds it):" >&2
  printf '  %s\n' "${missing[@]}" >&2
  fail=1
fi
if [ "$fail" -ne 0 ]; then
  exit 1
fi
echo "license_spdx: all $checked source files carry '$SPDX_ID'; LICENSE is Apache-2.0"
