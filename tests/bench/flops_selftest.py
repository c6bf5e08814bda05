#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks flops.py against a kernel of known cost: flops_selftest.py FLOPS_KERNEL_EXE.
Runs the kernel under callgrind (collecting inside flops_kernel only) for n = 1000 and expects
exactly 5 floating-point operations per iteration (within the loop set-up: +-2 per call)."""
import json, os, subprocess, sys, tempfile

exe = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
n = 1000
with tempfile.TemporaryDirectory() as d:
    out = os.path.join(d, "cg.out")
    subprocess.run(["valgrind", "--tool=callgrind", "--dump-instr=yes", "--dump-line=no",
                    "--compress-strings=no", "--compress-pos=no", "--toggle-collect=flops_kernel",
                    f"--callgrind-out-file={out}", exe, str(n)], check=True,
                   capture_output=True)
    r = json.loads(subprocess.run([sys.executable, os.path.join(here, "flops.py"), out, "1"],
                                  check=True, capture_output=True, text=True).stdout)
print(r)
if abs(r["flops_per_call"] - 5 * n) > 2 or r["unmapped_instr_per_call"] != 0:
    sys.exit(f"flops.py counted {r['flops_per_call']} for {5 * n} expected")
