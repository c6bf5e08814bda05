#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs everything the two cross targets need (Debian 12), only what is missing:
#   aarch64-linux-gnu  cross g++, qemu-aarch64, arm64 Cyclone DDS and GoogleTest
#   cortex-m7          arm-none-eabi gcc + newlib (+ libstdc++ headers), qemu-system-arm
# apt-get as root, or through sudo. Prints how long the install took and how much it added.
# Usage: toolchains/setup.sh [--check]   (--check, or ACS_NO_INSTALL=1 in the environment:
# install nothing, only report what is missing: exit 0 when nothing is, else exit 1 with the
# list). Before installing it prints what it is about to install.
set -euo pipefail

# Native (amd64) packages. cyclonedds-tools stays amd64: the host idlc generates the C code
# for the arm64 build. Eigen (Architecture: all) and toml++ (header-only; the project includes
# /usr/include/toml++ directly) are arch-independent headers, so the amd64 packages serve both.
# libstdc++-arm-none-eabi-dev is the C++ headers only (17 MB); the compiled libstdc++ for
# arm-none-eabi (libstdc++-arm-none-eabi-newlib, 1.5 GB) is not needed: the target program is
# linked by the C driver and uses no part of the C++ runtime library.
native=(
  cmake
  crossbuild-essential-arm64
  qemu-user
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev
  qemu-system-arm
  libeigen3-dev libtomlplusplus-dev
  cyclonedds-tools
)
# Foreign (arm64) packages: libraries the aarch64 build links against.
foreign=(
  cyclonedds-dev:arm64
  libgtest-dev:arm64
  libssl-dev:arm64      # libcrypto: the DDS Security profile's checks in the arm64 acs_task
)

check_only=0
if [ "${1:-}" = "--check" ] || [ "${ACS_NO_INSTALL:-0}" = 1 ]; then
  check_only=1
fi

is_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  elif [ $check_only -eq 0 ]; then
    echo "setup: not root and no sudo" >&2
    exit 1
  fi
fi

need_arch=0
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  need_arch=1
fi

missing=()
for p in "${native[@]}"; do
  is_installed "$p" || missing+=("$p")
done
for p in "${foreign[@]}"; do
  if [ $need_arch -eq 1 ] || ! is_installed "$p"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ] && [ $need_arch -eq 0 ]; then
  echo "setup: all cross-compilation packages are installed"
  exit 0
fi
if [ $check_only -eq 1 ]; then
  [ $need_arch -eq 1 ] && echo "setup: arm64 is not a dpkg foreign architecture"
  echo "setup: missing ${#missing[@]} of $(( ${#native[@]} + ${#foreign[@]} )): ${missing[*]}"
  exit 1
fi

echo "setup: will $([ $need_arch -eq 1 ] && echo "add the arm64 dpkg architecture and ")install" \
  "${#missing[@]} package(s) with ${sudo_cmd[*]:+${sudo_cmd[*]} }apt-get install" \
  "--no-install-recommends (and what they depend on): ${missing[*]}" \
  "  (ACS_NO_INSTALL=1 or --check: report only)"

installed_kib() {
  dpkg-query -W -f='${Installed-Size}\n' 2>/dev/null | awk '{s += $1} END {print s + 0}'
}

export DEBIAN_FRONTEND=noninteractive
start=$(date +%s)
before=$(installed_kib)
if [ $need_arch -eq 1 ]; then
  echo "setup: dpkg --add-architecture arm64"
  "${sudo_cmd[@]}" dpkg --add-architecture arm64
fi
# The arm64 lists must be fetched once after the architecture is added.
"${sudo_cmd[@]}" apt-get update -qq
echo "setup: installing ${missing[*]}"
# --no-remove: an arm64 -dev package must never make apt remove an amd64 one (refuse instead).
# Multi-Arch: same libraries must have one version for both architectures, so apt may upgrade
# an amd64 library (libc6, libssl3, ...) to the version of its arm64 twin.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends --no-remove "${missing[@]}" \
    >"$log" 2>&1; then
  cat "$log" >&2
  echo "setup: apt-get install failed" >&2
  exit 1
fi
grep -E '^(Need to get|After this operation|[0-9]+ upgraded)' "$log" || true
for p in "${native[@]}" "${foreign[@]}"; do
  if ! is_installed "$p"; then
    echo "setup: $p did not install" >&2
    exit 1
  fi
done
end=$(date +%s)
after=$(installed_kib)
echo "setup: installed in $((end - start)) s," \
  "$(( (after - before) / 1024 )) MiB added (dpkg Installed-Size)"
