#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The machine's own scheduling stalls during a network case (tests/network/case.sh).

A 10 ms absolute-time sleep loop on CLOCK_MONOTONIC outside the namespaces, doing nothing
else (no DDS, no network): every wake-up later than --threshold-s is written as
"<CLOCK_REALTIME at the wake-up, s> <lateness, s>" to OUT. check.py attributes to such a stall
the task's cycle slips that fall in the same second; slips without one are the link's or the
task's. Runs until SIGTERM/SIGINT (exit 0).

  stall_monitor.py OUT [--threshold-s 0.05]
"""
import signal
import sys
import time


def main():
    out = sys.argv[1]
    threshold = 0.05
    if len(sys.argv) == 4 and sys.argv[2] == "--threshold-s":
        threshold = float(sys.argv[3])
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    period = 0.01
    with open(out, "w", buffering=1) as f:
        target = time.monotonic() + period
        while not stop:
            delay = target - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            now = time.monotonic()
            late = now - target
            if late > threshold:
                f.write(f"{time.time():.6f} {late:.6f}\n")
                target = now  # re-phase, as the task does
            target += period
    return 0


if __name__ == "__main__":
    sys.exit(main())
