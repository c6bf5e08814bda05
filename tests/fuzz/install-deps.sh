#!/usr/bin/env bash
# Installs what the fuzz build needs beyond tests/install-deps.sh, only when missing
# (apt-get; sudo when not root): clang-14 and its compiler-rt (libclang-rt-14-dev holds
# libclang_rt.fuzzer, the libFuzzer that -fsanitize=fuzzer links, and the ASan/UBSan
# runtimes). Debian's libfuzzer-14-dev (a separate libFuzzer.a for -lFuzzer) is not needed.
# Called by tests/fuzz/run.sh; the ordinary test run (tests/run.sh) does not install clang.
set -euo pipefail
packages=(clang-14 libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "fuzz install-deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "fuzz install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
