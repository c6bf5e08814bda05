#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Runs a Cortex-M7 program that must fault: passes when it exits with status 3 and printed
# "HardFault" (toolchains/cortex-m7/startup.c). Usage: expect_fault.sh <command...>
out=$("$@" 2>&1)
rc=$?
printf '%s\nexit status %s\n' "$out" "$rc"
[ "$rc" -eq 3 ] && printf '%s' "$out" | grep -q 'HardFault'
