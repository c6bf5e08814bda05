#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the binary seed corpora of the libFuzzer harnesses (tests/fuzz/corpus/<harness>/).

Deterministic (fixed random seeds): re-running it rewrites the same files. The TOML seeds of
fuzz_task_config and fuzz_scenario_loader are copies of config/*.toml and
config/scenarios/*.toml plus hand-written ones, not generated here.
Usage: tests/fuzz/make_seeds.py
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(harness, name, data):
    d = os.path.join(HERE, "corpus", harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(bytes(data))


def i16(v):
    return struct.pack("<h", max(-32767, min(32767, int(round(v * 32767)))))


def sample_bytes(dt_code=0, omega=(0.0, 0.0, 0.0), quat=(1.0, 0.0, 0.0, 0.0),
                 q_b=(1.0, 0.0, 0.0), r_dir=(1.0, 0.0, 0.0), t_dir=(0.0, 1.0, 0.0),
                 mask=0, raw=(), flags=0):
    """fuzz_inputs.hpp next_time() + plausible_sample() + the flags byte."""
    b = bytearray([dt_code]) + struct.pack("<H", 99)      # 100 ms later
    for w in omega:
        b += i16(w / 0.02)
    for w in quat:
        b += i16(w)
    for w in q_b:
        b += i16(w)
    for w in r_dir:
        b += i16(w)
    b += i16(0.0)                                          # radius 7.3e6 m
    for w in t_dir:
        b += i16(w)
    b += struct.pack("<I", mask)
    for v in raw:                                          # special_or_raw(): 0xff = raw bits
        b += bytes([0xff]) + struct.pack("<d", v)
    b += bytes([flags])
    return b


def controller_seeds():
    h = "fuzz_controller_step"
    # Example 1 parameters, 300 nominal steps at 10 Hz (op 0 = one step).
    s = bytearray([0, 0])
    for k in range(300):
        s += bytes([0]) + sample_bytes(omega=(0.001, -0.002, 0.0005), quat=(0.9, 0.3, 0.2, 0.245))
    write(h, "example1_nominal", s)
    # Example 2 parameters (inertial direction), a REORIENT command (op 161) then steps.
    s = bytearray([1, 0]) + bytes([0]) + sample_bytes()
    s += bytes([161, 0]) + i16(0.0) + i16(0.0) + i16(1.0) + i16(0.0) + i16(0.0) + i16(0.0) + i16(0.0)
    for k in range(200):
        s += bytes([0]) + sample_bytes(quat=(0.7, 0.1, 0.7, 0.1))
    write(h, "example2_reorient", s)
    # Faults: NaN rate, Inf quaternion, a denormal, time going backwards, SAFE and back.
    s = bytearray([2, 0])
    for k in range(10):
        s += bytes([0]) + sample_bytes()
    s += bytes([0]) + sample_bytes(mask=0b1, raw=(float("nan"),))
    s += bytes([0]) + sample_bytes(mask=0b1000, raw=(float("inf"),))
    s += bytes([0]) + sample_bytes(mask=0b10, raw=(5e-324,))
    s += bytes([0]) + sample_bytes(dt_code=220)           # earlier
    s += bytes([165])                                      # declare_input_loss
    for k in range(20):
        s += bytes([0]) + sample_bytes()
    s += bytes([166])                                      # restart
    s += bytes([160, 2]) + bytes([0]) + sample_bytes()     # request_mode(REORIENT): refused
    write(h, "faults", s)
    # Bad parameter sets: a NaN inertia element, a negative gain, an unknown initial mode.
    write(h, "bad_params", bytes([0, 3, 0, 0, 0xff]) + struct.pack("<d", float("nan")) +
          bytes([9, 2, 47, 0, 5, 7]) + bytes([0]) + sample_bytes())
    rng = random.Random(1)
    for k in range(4):
        write(h, "random_%d" % k, bytes([k % 3, 0]) + bytes(rng.randrange(256) for _ in range(2000)))


def planner_seeds():
    h = "fuzz_planner"
    rng = random.Random(2)
    # All zeros: default limits, t0 = 0, q0 = q1 = x axis region (antipodal shape byte 0).
    write(h, "zeros", bytes(80))
    for k in range(6):
        write(h, "random_%d" % k, bytes(rng.randrange(256) for _ in range(160)))


def executive_seeds():
    """fuzz_executive.cpp: op byte, writer byte, then the op's own bytes."""
    h = "fuzz_executive"

    def sample_op(w=0, seq=0, flags=15, offset=0, **kw):
        # next_sequence (0: the next one), the sample, the source-time offset (0: on time)
        return bytes([0, w, seq]) + sample_bytes(flags=flags, **kw) + bytes([offset])

    cycle = bytes([6, 0])
    s = bytearray([0])
    for k in range(100):
        s += sample_op(omega=(0.001, 0.0, -0.001), quat=(0.9, 0.3, 0.2, 0.245)) + cycle
    write(h, "example1_nominal", s)
    # The defects of issue 12: a second writer's wrapped sequence, the writer's own glitch,
    # a source clock ahead, "sequence 1", an explicit restart, commands with a huge counter
    # from one operator and a fresh one from another, a vanished writer.
    s = bytearray([1])
    for k in range(5):
        s += sample_op() + cycle
    s += bytes([0, 1, 235, 0]) + sample_bytes(flags=15) + bytes([0]) + cycle  # writer 2: 2^64-1
    s += bytes([0, 0, 235, 0]) + sample_bytes(flags=15) + bytes([0]) + cycle  # own glitch
    s += bytes([0, 0, 0]) + sample_bytes(flags=15) + bytes([210, 0xff, 0xff]) + cycle  # ahead
    s += bytes([0, 0, 250]) + struct.pack("<Q", 1) + sample_bytes(flags=15) + bytes([0]) + cycle
    s += bytes([0, 0, 0]) + sample_bytes(flags=31) + bytes([0]) + cycle  # explicit restart
    s += bytes([3, 0, 220, 0]) + i16(0.0) * 6 + bytes([4, 0x10, 0x27])  # counter 2^64-1
    s += bytes([3, 1, 0, 1]) + bytes([4]) + struct.pack("<H", 100) + i16(0.0) * 6  # fresh writer
    s += bytes([5, 0])                                      # writer 1 vanishes
    for k in range(20):
        s += sample_op(w=2) + bytes([4, 0, 0xe8, 0x03]) + cycle
    s += bytes([7, 0])                                      # a realtime tick
    write(h, "issue12_defects", s)
    rng = random.Random(4)
    for k in range(4):
        write(h, "random_%d" % k, bytes([k % 3]) + bytes(rng.randrange(256) for _ in range(3000)))


if __name__ == "__main__":
    controller_seeds()
    planner_seeds()
    executive_seeds()
