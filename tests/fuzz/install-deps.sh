#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what the fuzz build needs beyond tests/install-deps.sh, only when missing
# (apt-get; sudo when not root): clang-14 and its compiler-rt (libclang-rt-14-dev holds
# libclang_rt.fuzzer, the libFuzzer that -fsanitize=fuzzer links, and the ASan/UBSan
# runtimes). Debian's libfuzzer-14-dev (a separate libFuzzer.a for -lFuzzer) is not needed.
# Called by tests/fuzz/run.sh; the ordinary test run (tests/run.sh) does not install clang.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
exec "$root/tests/install-deps.sh" clang-14 libclang-rt-14-dev
