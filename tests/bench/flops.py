#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Floating-point operations per call, by instrumentation: the instructions callgrind saw
executed (valgrind --tool=callgrind --dump-instr=yes --dump-line=no --compress-strings=no
--compress-pos=no --toggle-collect=...), each looked up in `objdump -d` of its object, and the
x86-64 floating-point arithmetic among them weighted by the operations it performs:
add/sub/mul/div/sqrt 1 per lane (sd/ss 1 lane, pd 2 or 4, ps 4 or 8), fused multiply-add 2 per
lane, x87 arithmetic 1. Moves, conversions, comparisons, min/max, rounding and sign/abs masks
(xorpd, andpd) are not counted.

  flops.py CALLGRIND_OUT CALLS   -> prints JSON {"flops_per_call", "fp_instr_per_call",
                                    "ir_per_call", "libm_flops_per_call"}
"""
import json
import re
import subprocess
import sys
from collections import defaultdict

ARITH = re.compile(r"^v?(add|sub|mul|div|sqrt|hadd|hsub|addsub)(sd|ss|pd|ps)$")
FMA = re.compile(r"^vf(n?)m(add|sub|addsub|subadd)(132|213|231)(sd|ss|pd|ps)$")
X87 = re.compile(r"^f(add|sub|subr|mul|div|divr|sqrt)p?$")


def lanes(suffix, operands):
    wide = "ymm" in operands
    zmm = "zmm" in operands
    if suffix in ("sd", "ss"):
        return 1
    if suffix == "pd":
        return 8 if zmm else (4 if wide else 2)
    return 16 if zmm else (8 if wide else 4)


def weight(mnemonic, operands):
    m = ARITH.match(mnemonic)
    if m:
        return lanes(m.group(2), operands)
    m = FMA.match(mnemonic)
    if m:
        return 2 * lanes(m.group(4), operands)
    if X87.match(mnemonic):
        return 1
    return 0


def parse_callgrind(path):
    counts = defaultdict(lambda: defaultdict(int))  # object -> address -> executions
    ob = None
    skip_next = False
    names = {}
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("ob="):
                ob = line[3:]
                m = re.match(r"^\((\d+)\)(?: (.*))?$", ob)
                if m:  # compressed names (not expected with --compress-strings=no)
                    if m.group(2):
                        names[m.group(1)] = m.group(2)
                    ob = names.get(m.group(1), ob)
                continue
            if line.startswith("calls="):
                skip_next = True  # the next cost line is the call's inclusive cost
                continue
            if line.startswith("0x") or line[:1].isdigit():
                if skip_next:
                    skip_next = False
                    continue
                parts = line.split()
                if len(parts) >= 2 and ob is not None:
                    counts[ob][int(parts[0], 16)] += int(parts[1])
    return counts


def disassemble(obj):
    table = {}
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", obj], capture_output=True,
                         text=True, check=True).stdout
    for line in out.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            table[int(m.group(1), 16)] = (m.group(2), m.group(3))
    return table


def main():
    path, calls = sys.argv[1], int(sys.argv[2])
    counts = parse_callgrind(path)
    flops = fp_instr = ir = libm = 0
    unknown = 0
    for obj, addrs in counts.items():
        table = disassemble(obj)
        for addr, n in addrs.items():
            ir += n
            ins = table.get(addr)
            if ins is None:
                unknown += n
                continue
            w = weight(*ins)
            if w:
                flops += w * n
                fp_instr += n
                if "libm" in obj:
                    libm += w * n
    print(json.dumps({"flops_per_call": flops / calls, "fp_instr_per_call": fp_instr / calls,
                      "ir_per_call": ir / calls, "libm_flops_per_call": libm / calls,
                      "unmapped_instr_per_call": unknown / calls}))


if __name__ == "__main__":
    main()
