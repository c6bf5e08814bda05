#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian 12 packages the project needs, only those missing (apt-get; sudo when
# not root). Usage: tests/install-deps.sh [PACKAGE...]   (no argument: the project's set
# below; with arguments: those packages instead, e.g. tests/fuzz/install-deps.sh's clang set;
# the cross-compilation set: toolchains/setup.sh)
# Before installing it prints the packages it is about to install. ACS_NO_INSTALL=1: install
# nothing, only report: exit 0 when nothing is missing, else exit 1 with the missing packages.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev                 # core
  libboost-dev                  # odeint (simulator)
  libgtest-dev libgmock-dev     # tests
  libbenchmark-dev valgrind     # benchmarks, instruction counts
  coinor-libipopt-dev           # benchmarks: the numerical terminal-reorientation peer (IPOPT)
  libtomlplusplus-dev libcli11-dev libgeographiclib-dev liberfa-dev gnuplot-nox  # simulator
  nlohmann-json3-dev            # simulator (summary.json)
  cyclonedds-dev cyclonedds-tools  # DDS (task and loopback)
  openssl libssl-dev            # DDS Security profile: test PKI (openssl CLI), checks (libcrypto)
  python3 python3-numpy         # tests/reference: the independent trajectory pins (numpy)
  nftables iproute2             # tests/network: the two-namespace test bed (loss, partitions)
  help2man dpkg-dev file        # packaging: man pages from --help, cpack -G DEB (dpkg-shlibdeps,
                                #   dpkg-architecture; file: CPack finds the ELF files to strip)
  systemd                       # packaging: systemd-analyze verify of the unit (no heavy deps)
  iceoryx                       # shared-memory loopback: iox-roudi (sim/with-roudi.sh)
)

if [ $# -gt 0 ]; then
  packages=("$@")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${ACS_NO_INSTALL:-0}" = 1 ]; then
  if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: ACS_NO_INSTALL=1: nothing missing (${#packages[@]} packages checked)"
    exit 0
  fi
  echo "install-deps: ACS_NO_INSTALL=1: missing ${#missing[@]} of ${#packages[@]}: ${missing[*]}"
  exit 1
fi
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install-deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install-deps: will install ${#missing[@]} package(s) with" \
  "${sudo_cmd[*]:+${sudo_cmd[*]} }apt-get install --no-install-recommends (and what they depend on):" \
  "${missing[*]}   (ACS_NO_INSTALL=1: report only)"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
