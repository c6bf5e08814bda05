#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# How busy the machine is before a timed benchmark case. Waits up to SETTLE_S for the
# 1-minute load average to fall to LOAD_MAX, then measures the share of all cores busy over
# 5 s (/proc/stat) and prints JSON: both figures and the verdict "comparable" (load average
# <= LOAD_MAX and at most 25 % busy).
#   tests/bench/machine_state.py LOAD_MAX [SETTLE_S]   (default 90)
import json
import os
import sys
import time

BUSY_MAX = 0.25


def cpu_times():
    fields = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    return sum(fields), fields[3] + fields[4]  # total, idle + iowait


def main():
    load_max = float(sys.argv[1])
    settle_s = float(sys.argv[2]) if len(sys.argv) > 2 else 90.0
    end = time.monotonic() + settle_s
    while os.getloadavg()[0] > load_max and time.monotonic() < end:
        time.sleep(2)
    t0, idle0 = cpu_times()
    time.sleep(5)
    t1, idle1 = cpu_times()
    busy = 1.0 - (idle1 - idle0) / max(1, t1 - t0)
    load = os.getloadavg()[0]
    json.dump({"load_avg_1min": load, "busy_fraction_5s": busy, "load_max": load_max,
               "busy_max": BUSY_MAX, "comparable": load <= load_max and busy <= BUSY_MAX},
              sys.stdout)
    print()


if __name__ == "__main__":
    main()
