#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Verdict of one network test-bed case (tests/network/case.sh writes the inputs).

Reads what each side recorded -- acs_task's exit line (its health counters), acs_sim's
summary.json and telemetry.csv, the two taps' CSV files (net_tap.cpp: every TorqueCommand and
ControllerHealth taken on the board, i.e. what the task published, and on the ground, i.e.
what crossed the link), the nftables/tc counters of both namespaces and the times at which
the case changed the link -- and asserts the expected behaviour (docs/network.md, "What is
asserted"). Prints one line per check and the figures, writes result.json, exits 0 if every
check passed, else 1. Standard library only (python3 >= 3.11 for tomllib).
"""
import argparse
import csv
import json
import math
import os
import re
import sys
import tomllib

SAFE = 3  # acs_msg_MODE_SAFE (idl/acs.idl)
STABILIZE = 1
TORQUE_WIRE_MIN_BYTES = 164  # one TorqueCommand on the wire, at least: IP+UDP 28, RTPS header
#                              20, DATA submessage 24, CDR payload 92 (idl/acs.idl)


class Verdict:
    def __init__(self, case):
        self.case = case
        self.checks = []
        self.figures = {}
        self.summary = []

    def expect(self, ok, what):
        self.checks.append((bool(ok), what))
        print(("  ok    " if ok else "  FAIL  ") + what)
        return bool(ok)

    def fig(self, key, value, show=None):
        self.figures[key] = value
        if show is not None:
            self.summary.append(show)

    def failed(self):
        return [w for ok, w in self.checks if not ok]


def other(side):
    return "ground" if side == "board" else "board"


def read_events(d):
    ev = {}
    p = os.path.join(d, "events")
    if os.path.exists(p):
        for line in open(p):
            k, v = line.split()
            ev.setdefault(k, []).append(float(v))
    return ev


def read_counters(d):
    """{label: {side: {tx: (p, b), rx: ..., escaped: ..., fault_dropped: n}}, 'tbf_dropped': n}"""
    out = {}
    p = os.path.join(d, "counters")
    if not os.path.exists(p):
        return out
    for line in open(p):
        f = line.split()
        if f[0] == "tbf_dropped":
            out["tbf_dropped"] = int(f[1]) if len(f) > 1 and f[1].isdigit() else 0
            continue
        label, side = f[0], f[1]
        c = {"tx": (int(f[3]), int(f[4])), "rx": (int(f[6]), int(f[7])),
             "escaped": (int(f[9]), int(f[10])), "fault_dropped": int(f[12])}
        out.setdefault(label, {})[side] = c
    return out


def read_stalls(d):
    """[(start, end)] of the machine's scheduling stalls (stall_monitor.py), CLOCK_REALTIME."""
    p = os.path.join(d, "stalls")
    out = []
    if os.path.exists(p):
        for line in open(p):
            t, late = (float(x) for x in line.split())
            out.append((t - late, t))
    return out


def read_exits(d):
    out = {}
    p = os.path.join(d, "exits")
    if os.path.exists(p):
        for line in open(p):
            f = line.split()
            prefix = ""
            if len(f) % 2 == 1:
                prefix, f = f[0] + ".", f[1:]
            for k, v in zip(f[0::2], f[1::2]):
                out[prefix + k] = int(v)
    return out


def task_line(path):
    """acs_task's exit line (every health counter, name=value) and its lateness line."""
    counters, late = {}, {}
    if not os.path.exists(path):
        return counters, late
    for line in open(path, errors="replace"):
        if line.startswith("acs_task: stopped:"):
            for kv in line.split()[2:]:
                k, _, v = kv.partition("=")
                if v.lstrip("-").isdigit():
                    counters[k] = int(v)
        m = re.match(r"acs_task: wake-up lateness over (\d+) ticks: p50 (-?\d+) ns, p99 (-?\d+) ns, max (-?\d+) ns", line)
        if m:
            late = {"ticks": int(m[1]), "p50_ns": int(m[2]), "p99_ns": int(m[3]), "max_ns": int(m[4])}
    return counters, late


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def torques(path):
    rows = []
    for r in read_csv(path):
        rows.append({"rx": int(r["rx_ns"]) * 1e-9, "src": int(r["src_ns"]) * 1e-9,
                     "seq": int(r["sequence"]), "sample": int(r["sample_sequence"]),
                     "t_ns": r["t_ns"], "mode": int(r["mode"]), "status": int(r["status"]),
                     "tau": (r["tx"], r["ty"], r["tz"])})
    return rows


def summary(d):
    p = os.path.join(d, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else {}


def quantile(v, q):
    if not v:
        return float("nan")
    s = sorted(v)
    return s[int(math.floor(q * (len(s) - 1)))]


def finite_within(values, limit):
    bad = []
    for v in values:
        x = float(v)
        if not math.isfinite(x) or abs(x) > limit * (1 + 1e-12):
            bad.append(v)
    return bad


def tc_rate_bits(rate):
    """A tc rate ("12kbit", "1.5mbit", "2000bps", "64kbps") in bit/s (tc(8): bps = bytes/s)."""
    m = re.fullmatch(r"([0-9.]+)\s*([kmgt]?)(bit|bps)?", rate.strip().lower())
    if not m:
        raise ValueError(f"tc rate {rate!r}")
    scale = {"": 1, "k": 1e3, "m": 1e6, "g": 1e9, "t": 1e12}[m[2]]
    return float(m[1]) * scale * (8 if m[3] == "bps" else 1)


def binomial_ok(dropped, n, p):
    """dropped of n packets at drop probability p: within 5 sigma (and at least one drop)."""
    if n <= 0:
        return False
    sigma = math.sqrt(n * p * (1 - p))
    return dropped >= 1 and abs(dropped - n * p) <= 5 * sigma + 1


# ---- realtime ----------------------------------------------------------------------------------
def check_realtime(v, a, cfg):
    d = a.dir
    rate = cfg["executive"]["rate_hz"]
    period = 1.0 / rate
    timeout = cfg["executive"]["sample_timeout_s"]
    limit = max(cfg["limits"]["torque_Nm"])
    act_timeout = 1.0  # Example 1 has no [actuator]: command_timeout_s default 1 s
    recovery_bound = 3.0  # s after the link is back: valid_steps_to_recover samples + resumption
    ev = read_events(d)
    cnt = read_counters(d)
    ex = read_exits(d)
    task, late = task_line(os.path.join(d, "task.log"))
    s = summary(os.path.join(d, "out"))
    tel = read_csv(os.path.join(d, "out", "telemetry.csv"))
    bt = torques(os.path.join(d, "btap_torques.csv"))
    gt = torques(os.path.join(d, "gtap_torques.csv"))
    bh = read_csv(os.path.join(d, "btap_health.csv"))
    stalls = read_stalls(d)

    v.expect(ex.get("sim_exit") == 0 and ex.get("task_exit") == 0 and ex.get("btap_exit") == 0
             and ex.get("gtap_exit") == 0,
             f"processes exit 0 (acs_sim {ex.get('sim_exit')}, acs_task {ex.get('task_exit')}, "
             f"taps {ex.get('btap_exit')}/{ex.get('gtap_exit')})")
    if not (task and s and tel and bt and "run_start" in ev):
        v.expect(False, "every record present (task exit line, summary.json, telemetry, taps, events)")
        return
    esc = [cnt.get("end", {}).get(side, {}).get("escaped", (-1, 0))[0] for side in ("board", "ground")]
    v.expect(esc == [0, 0], f"no packet left the two namespaces (escaped: board {esc[0]}, ground {esc[1]})")

    run0, sim_end = ev["run_start"][0], ev["sim_end"][0]
    t_task = ev["task_end"][0] - ev["task_start"][0]
    ticks, slips = task.get("ticks", 0), task.get("cycle_slips", -1)
    v.fig("ticks", ticks)
    v.fig("cycle_slips", slips)
    v.fig("max_wake_late_ms", task.get("max_wake_late_ns", 0) * 1e-6)
    v.fig("wake_late_p99_ms", late.get("p99_ns", 0) * 1e-6)
    # The task's first tick comes after its DDS start (< 1 s); it stops at task_end. A slip
    # re-phases the loop: ticks + slips are the periods it lived through.
    v.expect(ticks + max(slips, 0) >= 0.95 * (t_task - 1.0) * rate,
             f"the task kept its rate: {ticks} ticks + {slips} slipped in {t_task:.1f} s at {rate:g} Hz")
    # Slips located to the second by the board tap's health (cycle_slips, about 1 Hz); those in
    # a second in which the stall monitor saw the machine itself stall for at least half a
    # period are the machine's; the others must be (nearly) none.
    marks = [(float(h["rx_ns"]) * 1e-9, int(h["cycle_slips"])) for h in bh]
    marks.append((ev["task_end"][0] + 0.5, slips))
    big = [(s0, s1) for s0, s1 in stalls if s1 - s0 >= 0.5 * period]
    machine, unexplained, prev_t, prev_n = 0, 0, ev["task_start"][0], 0
    for t, n in marks:
        if n > prev_n:
            if any(s1 > prev_t - 0.2 and s0 < t for s0, s1 in big):
                machine += n - prev_n
            else:
                unexplained += n - prev_n
        prev_t, prev_n = t, max(prev_n, n)
    v.fig("cycle_slips_in_machine_stalls", machine)
    v.fig("machine_stalls_over_half_a_period", len(big))
    v.fig("longest_machine_stall_ms", max((s1 - s0 for s0, s1 in stalls), default=0.0) * 1e3)
    v.expect(0 <= slips and unexplained <= max(2, 0.01 * ticks),
             f"cycle slips {slips}: {machine} in {len(big)} stall(s) of the machine itself (longest "
             f"{max((s1 - s0 for s0, s1 in stalls), default=0.0) * 1e3:.0f} ms, stall monitor), "
             f"{unexplained} otherwise (<= max(2, 1 % of ticks)); wake-up lateness p99 "
             f"{late.get('p99_ns', 0) * 1e-6:.2f} ms, max {task.get('max_wake_late_ns', 0) * 1e-6:.1f} ms")
    v.summary.append(f"slips {slips}/{ticks}" + (f" ({machine} in machine stalls)" if machine else ""))

    # Every torque: on the board (all the task published), on the ground (all that crossed),
    # in the simulator (commanded and applied).
    bad = finite_within([x for r in bt + gt for x in r["tau"]], limit)
    cols = ["torque_cmd_B_x", "torque_cmd_B_y", "torque_cmd_B_z"]
    bad += finite_within([r[c] for r in tel if r["reply_received"] == "1" for c in cols], limit)
    bad += finite_within([r[c] for r in tel for c in ("torque_B_x", "torque_B_y", "torque_B_z")], limit)
    v.expect(not bad, f"every torque finite and within {limit:g} N·m ({len(bt)} published, {len(gt)} "
                      f"received on the ground, {len(tel)} steps){' bad: ' + str(bad[:3]) if bad else ''}")

    def dups(rows):
        return sum(1 for x, y in zip(rows, rows[1:]) if y["seq"] <= x["seq"])
    v.expect(dups(bt) == 0 and dups(gt) == 0 and task.get("samples_out_of_order", -1) == 0,
             f"no duplicate: torques on board {dups(bt)}, on ground {dups(gt)}; samples out of "
             f"order at the task {task.get('samples_out_of_order')}")
    bseq = {r["seq"]: r for r in bt}
    altered = [r["seq"] for r in gt if r["seq"] not in bseq or
               (bseq[r["seq"]]["sample"], bseq[r["seq"]]["t_ns"], bseq[r["seq"]]["mode"],
                bseq[r["seq"]]["tau"]) != (r["sample"], r["t_ns"], r["mode"], r["tau"])]
    v.expect(not altered, f"every torque the ground received is one the task published, unaltered "
                          f"({len(altered)} not)")
    published = task.get("torques_published", -1)
    contiguous = all(y["seq"] == x["seq"] + 1 for x, y in zip(bt, bt[1:]))
    v.expect(contiguous and bt[-1]["seq"] == published,
             f"the board tap saw every torque from its start: last sequence {bt[-1]['seq']} = "
             f"torques_published {published}")
    v.expect(gt and gt[-1]["seq"] == published,
             f"the task's last torque (its zero on SIGTERM) reached the ground: "
             f"{gt[-1]['seq'] if gt else None} of {published}")

    # Samples: what the simulator sent against what the task received and counted missing.
    sent = s["dds"]["samples_sent"]
    received, missing = task.get("samples_received", -1), task.get("samples_missing", -1)
    switches = task.get("sample_writer_switches", 0)
    # A stream starts at its first used sample (docs/task.md): samples before it are no gap.
    # In realtime one can be lost so, when the task's first tick with samples wakes late and the
    # reader's KEEP_LAST 1 history holds only the newer one. The board tap knows the first used
    # sample when it saw every answered torque (the task's cycles = answered torques).
    answered_bt = [r for r in bt if r["sample"] > 0]
    unseen = task.get("cycles", 0) - len(answered_bt)
    first_used = answered_bt[0]["sample"] if answered_bt else 1
    lost_start_max = first_used - 1 - max(unseen, 0)
    lost_start_min = lost_start_max if unseen == 0 else 0
    unaccounted = sent - received - missing
    v.fig("samples_sent", sent)
    v.fig("samples_received", received)
    v.fig("samples_missing", missing)
    v.fig("samples_lost_before_first_used", lost_start_max if unseen == 0 else None)
    v.fig("writer_switches", switches)
    if switches == 0:
        v.expect(unseen >= 0 and lost_start_min <= unaccounted <= lost_start_max,
                 f"samples: sent {sent} = received {received} + missing {missing} (task's count) + "
                 f"{unaccounted} before the first used sample (board tap: "
                 f"{lost_start_min}..{lost_start_max})")
    else:
        # A writer switch (the participant's lease ran out and discovery came back) starts a
        # new stream: what was lost across it is no gap of a stream, so bound it by the outage.
        bound = (a.fault_s + recovery_bound) * rate + 2 + lost_start_max
        v.expect(lost_start_min <= unaccounted <= bound,
                 f"samples: sent {sent} = received {received} + missing {missing} + {unaccounted} "
                 f"lost across {switches} writer switch(es) or before the first used sample "
                 f"(<= {bound:.0f}: the outage)")
    v.fig("replies", s["dds"]["replies"])
    v.fig("actuator_timeouts", s["actuator_timeouts"])

    # The actuator model: applied = commanded when a torque came, held for less than its
    # timeout, zero after it.
    last_cmd_t, held, zeroed, wrong = None, ("0", "0", "0"), 0, []
    for r in tel:
        t = float(r["t_s"])
        applied = tuple(float(r[c]) for c in ("torque_B_x", "torque_B_y", "torque_B_z"))
        if r["reply_received"] == "1":
            cmd = tuple(float(r[c]) for c in cols)
            if applied != cmd:
                wrong.append(r["step"])
            last_cmd_t, held = t, cmd
        elif last_cmd_t is not None and t - last_cmd_t >= act_timeout - 1e-9:
            zeroed += 1
            if applied != (0.0, 0.0, 0.0):
                wrong.append(r["step"])
        elif last_cmd_t is not None and applied != tuple(float(x) for x in held):
            wrong.append(r["step"])
    v.fig("steps_zeroed_by_actuator_timeout", zeroed)
    v.expect(not wrong, f"actuator: applied = commanded, held below its {act_timeout:g} s timeout, zero "
                        f"after it ({zeroed} steps zeroed, {s['actuator_timeouts']} timeouts; "
                        f"wrong at steps {wrong[:5]})")

    lat = [(r["rx"] - r["src"]) * 1e3 for r in gt if run0 <= r["rx"] <= sim_end]
    v.fig("ground_torque_one_way_ms_p50", quantile(lat, 0.5))
    v.fig("ground_torque_one_way_ms_p99", quantile(lat, 0.99))

    def safe_zeros(rows, t0, t1):
        return [r for r in rows if t0 <= r["rx"] <= t1 and r["sample"] == 0 and r["mode"] == SAFE]

    def answered(rows, t0, t1):
        return [r for r in rows if t0 <= r["rx"] <= t1 and r["sample"] > 0]

    def max_gap(rows, t0, t1):
        ts = [t0] + [r["rx"] for r in rows if t0 <= r["rx"] <= t1] + [t1]
        return max(b - a for a, b in zip(ts, ts[1:]))

    side = a.fault_side
    link_losses = task.get("link_losses", -1)
    v.fig("link_losses", link_losses)
    if a.fault in ("loss", "burst"):
        p = a.loss_pct / 100.0 if a.fault == "loss" else None
        v.expect(link_losses == 0 and not safe_zeros(bt, run0 + 0.5, sim_end),
                 f"never SAFE: link_losses {link_losses}, SAFE zero torques in the run "
                 f"{len(safe_zeros(bt, run0 + 0.5, sim_end))}")
        v.expect(s["actuator_timeouts"] == 0, f"the actuator never timed out ({s['actuator_timeouts']})")
        sides = [side] if a.fault == "loss" else ["board", "ground"]
        for sd in sides:
            c0, c1 = cnt["fault_begin"], cnt["fault_end"]
            n = c1[sd]["tx"][0] - c0[sd]["tx"][0]
            dropped = c1[other(sd)]["fault_dropped"] - c0[other(sd)]["fault_dropped"]
            v.fig(f"{sd}_packets_sent_in_fault", n)
            v.fig(f"{sd}_packets_dropped", dropped)
            if p is not None:
                v.expect(binomial_ok(dropped, n, p),
                         f"the link dropped {dropped} of {n} packets {sd} -> other side "
                         f"({100.0 * dropped / max(n, 1):.2f} %, set {a.loss_pct:g} %)")
                v.summary.append(f"dropped {dropped}/{n} ({100.0 * dropped / max(n, 1):.1f} %)")
            else:
                v.expect(dropped > 0, f"the bursts dropped {dropped} packets {sd} -> other side")
        t_on, t_off = ev["fault_on"][0], (ev["fault_off"][-1] if "fault_off" in ev else sim_end)
        n_b = len(answered(bt, t_on, t_off))
        n_g_gaps = sum(1 for x in answered(bt, t_on, t_off)
                       if x["seq"] not in {r["seq"] for r in gt})
        v.fig("torques_published_in_fault", n_b)
        v.fig("torques_not_delivered", n_g_gaps)
        if a.fault == "loss":
            # Reliability repairs the loss: without it about p of the samples (ground -> board)
            # or of the torques (board -> ground) would never arrive.
            if side == "ground":
                # A slipped tick leaves its sample to be overwritten in the reader's KEEP_LAST 1
                # history: that one is missing by the task's lateness, not the link's.
                bound = max(2, 0.25 * p * sent)
                link_missing = max(0, missing - max(slips, 0))
                v.expect(link_missing <= bound,
                         f"reliability repaired the sample loss: {missing} samples missing of {sent}, "
                         f"{link_missing} beyond the {slips} slipped ticks (<= {bound:.1f}; unrepaired "
                         f"~{p * sent:.0f})")
                v.summary.append(f"samples missing {missing}/{sent}")
            else:
                bound = max(2, 0.25 * p * n_b)
                v.expect(n_g_gaps <= bound, f"reliability repaired the torque loss: {n_g_gaps} of {n_b} "
                                            f"torques never reached the ground (<= {bound:.1f}; "
                                            f"unrepaired ~{p * n_b:.0f})")
                v.summary.append(f"torques lost {n_g_gaps}/{n_b}")
        else:
            # After each burst the stream is back before the sample timeout.
            worst = max(max_gap(gt, t0, t0 + a.fault_s + 1.5) for t0 in ev["fault_on"])
            v.fig("longest_ground_torque_gap_s", worst)
            v.expect(worst <= a.fault_s + 0.5, f"torques back within 0.5 s of each {a.fault_s:g} s burst "
                                               f"(longest gap {worst:.2f} s)")
            v.summary.append(f"longest gap {worst:.2f} s, missing {missing}")
    elif a.fault in ("partition", "ifrestart") and side in ("both", "board") and not (
            a.fault == "partition" and side == "board"):
        # Both directions down (a partition, or the board's interface down).
        t_on, t_off = ev["fault_on"][0], ev["fault_off"][0]
        v.expect(link_losses == 1, f"one link loss counted ({link_losses})")
        safe = safe_zeros(bt, t_on - 0.2, t_off)
        if v.expect(bool(safe), "the task published SAFE zero torques during the outage"):
            t_safe = safe[0]["rx"]
            t_last = max(r["rx"] for r in bt if r["sample"] > 0 and r["rx"] < t_safe)
            onset = t_safe - t_last
            v.fig("safe_after_last_sample_s", onset)
            v.fig("safe_after_fault_s", t_safe - t_on)
            v.expect(timeout - 0.005 <= onset <= timeout + 2 * period + 0.05,
                     f"SAFE {onset:.3f} s after the last sample answered (sample timeout {timeout:g} s "
                     f"+ at most 2 periods), {t_safe - t_on:.3f} s after the link went")
            v.expect(t_last <= t_on + period + 0.05, f"no sample answered after the link went "
                                                     f"(last {t_last - t_on:+.3f} s)")
            n_safe = len(safe_zeros(bt, t_safe, t_off))
            v.expect(n_safe >= 0.9 * (t_off - t_safe) * rate,
                     f"a SAFE zero torque every tick of the outage ({n_safe} in {t_off - t_safe:.1f} s)")
            v.summary.append(f"SAFE after {onset:.2f} s")
        after = [r for r in gt if r["rx"] > t_off and r["sample"] > 0 and r["mode"] != SAFE]
        if v.expect(bool(after), "the ground received controller torques again after the link came back"):
            rec = after[0]["rx"] - t_off
            first = [r for r in bt if r["rx"] > t_off and r["sample"] > 0][0]["rx"] - t_off
            v.fig("recovery_first_sample_answered_s", first)
            v.fig("recovery_stabilize_on_ground_s", rec)
            v.expect(rec <= recovery_bound, f"recovered: first sample answered {first:.2f} s and "
                                            f"STABILIZE on the ground {rec:.2f} s after the link came back "
                                            f"(<= {recovery_bound:g} s)")
            v.summary.append(f"recovered {rec:.2f} s")
            tail = [r for r in gt if r["rx"] > after[0]["rx"] and r["rx"] <= sim_end]
            v.expect(all(r["mode"] != SAFE for r in tail), "no SAFE after the recovery")
        v.expect(zeroed >= (t_off - t_on - act_timeout) * rate - 2 and s["actuator_timeouts"] >= 1,
                 f"the actuator zeroed the torque after its timeout ({zeroed} steps, "
                 f"{s['actuator_timeouts']} timeout(s))")
    elif a.fault == "partition" and side == "board":
        # One direction: board -> ground blocked. Samples pass, torques do not (until the
        # clearing of the rule began: fault_end_begin).
        t_on, t_off = ev["fault_on"][0], ev["fault_off"][0]
        t_end = ev.get("fault_end_begin", [t_off])[0]
        v.expect(link_losses == 0 and not safe_zeros(bt, run0 + 0.5, sim_end),
                 f"the task never lost its samples (link_losses {link_losses}, no SAFE)")
        n_ans = len(answered(bt, t_on, t_off))
        v.expect(n_ans >= 0.9 * (t_off - t_on) * rate,
                 f"samples passed: the task answered {n_ans} in the {t_off - t_on:.1f} s of the partition")
        crossed = [r for r in gt if t_on + 0.1 < r["rx"] < t_end]
        v.expect(not crossed, f"torques did not pass: {len(crossed)} reached the ground during it")
        v.expect(zeroed >= (t_off - t_on - act_timeout) * rate - 2 and s["actuator_timeouts"] >= 1,
                 f"the actuator zeroed the torque after its timeout ({zeroed} steps, "
                 f"{s['actuator_timeouts']} timeout(s))")
        back = [r for r in gt if r["rx"] > t_off]
        if v.expect(bool(back), "torques reached the ground again"):
            rec = back[0]["rx"] - t_off
            v.fig("recovery_torques_on_ground_s", rec)
            v.expect(rec <= 1.0 and back[0]["mode"] == STABILIZE,
                     f"torques back on the ground {rec:.2f} s after the link came back, STABILIZE")
            v.summary.append(f"torques back {rec:.2f} s")
    elif a.fault == "rate":
        t_on, t_off = ev["fault_on"][0], ev["fault_off"][0]
        b0, b1 = cnt["baseline_begin"]["board"], cnt["baseline_end"]["board"]
        span = ev["baseline_end"][0] - ev["baseline_begin"][0]
        egress = (b1["tx"][1] - b0["tx"][1]) * 8 / span
        n_pub = len(answered(bt, ev["baseline_begin"][0], ev["baseline_end"][0]))
        need = n_pub / span * 2 * TORQUE_WIRE_MIN_BYTES * 8  # two ground readers: acs_sim, the tap
        v.fig("board_egress_before_limit_kbit_s", egress / 1e3)
        v.fig("torque_stream_need_kbit_s_at_least", need / 1e3)
        limit_bits = tc_rate_bits(a.rate)
        v.fig("limit_kbit_s", limit_bits / 1e3)
        v.expect(limit_bits < need, f"the limit {limit_bits / 1e3:g} kbit/s is below the torque stream's "
                                    f"need (>= {need / 1e3:.1f} kbit/s; the board sent {egress / 1e3:.1f} "
                                    f"kbit/s before it)")
        v.expect(cnt.get("tbf_dropped", 0) > 0, f"tbf dropped {cnt.get('tbf_dropped', 0)} packets")
        pub = answered(bt, t_on, t_off)
        got = [r for r in gt if t_on <= r["rx"] <= t_off]
        frac = len(got) / max(len(pub), 1)
        gap = max_gap(gt, t_on, t_off)
        lat_in = [(r["rx"] - r["src"]) * 1e3 for r in got]
        v.fig("torques_delivered_under_limit", len(got))
        v.fig("torques_published_under_limit", len(pub))
        v.fig("longest_ground_torque_gap_under_limit_s", gap)
        v.fig("one_way_ms_p99_under_limit", quantile(lat_in, 0.99))
        v.expect(frac < 0.75, f"the limit bound: {len(got)} of {len(pub)} torques delivered during it "
                              f"({100 * frac:.0f} %), longest gap {gap:.2f} s, one-way p99 "
                              f"{quantile(lat_in, 0.99):.0f} ms")
        v.expect(link_losses == 0, f"samples unaffected: no link loss ({link_losses})")
        v.summary.append(f"{len(got)}/{len(pub)} torques, gap {gap:.1f} s")
        back = [r for r in gt if r["rx"] > t_off]
        late_win = [r for r in gt if t_off + 2.0 <= r["rx"] <= sim_end]
        span2 = sim_end - t_off - 2.0
        if v.expect(bool(back), "torques on the ground after the limit was lifted"):
            v.fig("recovery_after_limit_s", back[0]["rx"] - t_off)
            v.expect(back[0]["rx"] - t_off <= 2.0 and len(late_win) >= 0.9 * span2 * rate,
                     f"full rate again: first torque {back[0]['rx'] - t_off:.2f} s after, then "
                     f"{len(late_win) / max(span2, 1e-9):.1f} torques/s")
    v.summary.append(f"one-way p99 {quantile(lat, 0.99):.1f} ms")


# ---- lockstep ----------------------------------------------------------------------------------
def lockstep_part(v, a, name, steps_expected=None, health_at_end=False):
    """health_at_end: the task's counters as its last health reached the simulator at the end
    of the run (summary.json dds.task) instead of its exit line: the task went on running after
    the run (secure_link's consoles) and rightly counted the end of the samples a link loss."""
    d = os.path.join(a.dir, name)
    ex = read_exits(a.dir)
    task, _ = task_line(os.path.join(d, "task.log"))
    s = summary(os.path.join(d, "out"))
    if health_at_end:
        v.fig(f"{name}_task_exit_line_link_losses", task.get("link_losses"))
        task = s.get("dds", {}).get("task", {}) if s else {}
    if not v.expect(ex.get(f"{name}.sim_exit") == 0 and ex.get(f"{name}.task_exit") == 0 and s,
                    f"{name}: processes exit 0 (acs_sim {ex.get(name + '.sim_exit')}, acs_task "
                    f"{ex.get(name + '.task_exit')})"):
        return None
    dd = s["dds"]
    v.expect(dd["replies"] == s["steps"] == dd["samples_sent"] and dd["reply_timeouts"] == 0
             and dd["unmatched_replies"] == 0,
             f"{name}: every sample answered once: {dd['replies']} torques for {dd['samples_sent']} "
             f"samples, {dd['reply_timeouts']} timeouts, {dd['unmatched_replies']} unmatched")
    v.expect(task.get("samples_received") == dd["samples_sent"] and task.get("samples_missing") == 0
             and task.get("samples_out_of_order") == 0 and task.get("link_losses") == 0,
             f"{name}: the task received {task.get('samples_received')} of {dd['samples_sent']}, "
             f"missing {task.get('samples_missing')}, out of order {task.get('samples_out_of_order')}, "
             f"link losses {task.get('link_losses')}" + (" (its last health in the run)" if health_at_end else ""))
    v.fig(f"{name}_rtt_p50_us", dd["round_trip_p50_s"] * 1e6)
    v.fig(f"{name}_rtt_p99_us", dd["round_trip_p99_s"] * 1e6)
    v.fig(f"{name}_rtt_max_us", dd["round_trip_max_s"] * 1e6)
    return open(os.path.join(d, "out", "telemetry.csv"), "rb").read()


def check_escaped(v, a):
    cnt = read_counters(a.dir)
    esc = [cnt.get("after", {}).get(side, {}).get("escaped", (-1, 0))[0] for side in ("board", "ground")]
    v.expect(esc == [0, 0], f"no packet left the two namespaces (escaped: board {esc[0]}, ground {esc[1]})")
    return cnt


def check_rtt(v, a, cfg):
    tel = {n: lockstep_part(v, a, n) for n in ("loopback", "veth_unicast", "veth_multicast")}
    check_escaped(v, a)
    if all(t is not None for t in tel.values()):
        v.expect(tel["loopback"] == tel["veth_unicast"] == tel["veth_multicast"],
                 "the three runs' telemetry is identical to the byte")
    f = v.figures
    if "loopback_rtt_p50_us" in f and "veth_unicast_rtt_p50_us" in f:
        for n in ("loopback", "veth_unicast", "veth_multicast"):
            if f"{n}_rtt_p50_us" in f:
                v.summary.append(f"{n.replace('veth_', 'veth ')} {f[n + '_rtt_p50_us']:.0f}/{f[n + '_rtt_p99_us']:.0f} µs")
        v.fig("ratio_p50_veth_unicast_over_loopback", f["veth_unicast_rtt_p50_us"] / f["loopback_rtt_p50_us"])


def check_lockstep_loss(v, a, cfg):
    clean = lockstep_part(v, a, "clean")
    lossy = lockstep_part(v, a, "lossy")
    cnt = check_escaped(v, a)
    if clean is not None and lossy is not None:
        v.expect(clean == lossy, "with the loss the telemetry is identical to the byte to the clean run's")
    p = a.loss_pct / 100.0
    for side in ("board", "ground"):
        c0, c1 = cnt["clean_done"], cnt["after"]
        n = c1[side]["tx"][0] - c0[side]["tx"][0]
        dropped = c1[other(side)]["fault_dropped"] - c0[other(side)]["fault_dropped"]
        v.fig(f"{side}_packets_dropped", dropped)
        v.fig(f"{side}_packets_sent_in_fault", n)
        v.expect(binomial_ok(dropped, n, p), f"the link dropped {dropped} of {n} packets {side} -> other "
                                            f"side ({100.0 * dropped / max(n, 1):.2f} %, set {a.loss_pct:g} %)")
        v.summary.append(f"{side[0]}→ dropped {dropped}/{n}")
    f = v.figures
    if "lossy_rtt_p50_us" in f:
        v.summary.append(f"rtt clean {f['clean_rtt_p50_us']:.0f}/{f['clean_rtt_p99_us']:.0f} µs, "
                         f"lossy {f['lossy_rtt_p50_us']:.0f}/{f['lossy_rtt_p99_us'] / 1e3:.1f}k µs")


def check_netem(v, a, cfg):
    clean = lockstep_part(v, a, "clean")
    delayed = lockstep_part(v, a, "delayed")
    check_escaped(v, a)
    if clean is not None and delayed is not None:
        v.expect(clean == delayed, "with the delay the telemetry is identical to the clean run's")
        p50 = v.figures["delayed_rtt_p50_us"] * 1e-3
        v.expect(15.0 <= p50 <= 40.0, f"round trip p50 {p50:.1f} ms with 10 ± 2 ms each way")
        v.summary.append(f"rtt p50 {p50:.1f} ms")


# ---- the board build on the link; the secure profile on the link (issue 15 item 5) -------------
PSI_TOL_DEG = 1e-6  # as tests/cross/loopback.sh


def read_procs(d):
    """{name: {netns, exe, program, machine}} (case.sh proc_note)."""
    out = {}
    p = os.path.join(d, "procs")
    if os.path.exists(p):
        for line in open(p):
            f = line.split()
            out[f[0]] = dict(zip(f[1::2], f[2::2]))
    return out


def namespaces(d):
    """(board, ground) namespace names from the case's notes."""
    p = os.path.join(d, "notes")
    for line in open(p) if os.path.exists(p) else []:
        m = re.match(r"namespaces (\S+) (\S+),", line)
        if m:
            return m[1], m[2]
    return None, None


def psi_compare(v, a, first, second):
    """Ψ0 and final Ψ of two lockstep runs within PSI_TOL_DEG; the largest |ΔΨ| over the run."""
    s1, s2 = (summary(os.path.join(a.dir, n, "out")) for n in (first, second))
    for n, s in ((first, s1), (second, s2)):
        v.expect(s.get("status") == "ok" and s.get("replies_missing", -1) == 0,
                 f"{n}: status {s.get('status')}, {s.get('steps')} steps, replies missing "
                 f"{s.get('replies_missing')}")
    for key in ("psi0_deg", "psi_final_deg"):
        x1, x2 = s1.get(key), s2.get(key)
        ok = isinstance(x1, (int, float)) and isinstance(x2, (int, float))
        diff = abs(x1 - x2) if ok else float("nan")
        v.fig(f"{first}_{key}", x1)
        v.fig(f"{second}_{key}", x2)
        v.fig(f"{key}_difference", diff)
        v.expect(ok and diff <= PSI_TOL_DEG,
                 f"{key}: {first} {x1!r}, {second} {x2!r}, |difference| {diff:.3g} deg (<= {PSI_TOL_DEG:g})")
    # Beyond tests/cross/loopback.sh (which prints the largest difference over the run but
    # asserts only the two values): near the end of Example 1 Ψ is about 2e-6 deg and a run
    # 100 s shorter ends within 1e-6 deg of the full one; so the runs must also have the same
    # steps, and Ψ must agree within the tolerance at every step.
    t1 = read_csv(os.path.join(a.dir, first, "out", "telemetry.csv"))
    t2 = read_csv(os.path.join(a.dir, second, "out", "telemetry.csv"))
    worst, at = float("nan"), None
    if t1 and len(t1) == len(t2):
        worst, at = max((abs(float(x["psi_deg"]) - float(y["psi_deg"])), x["step"]) for x, y in zip(t1, t2))
    v.fig("largest_psi_difference_over_run_deg", worst)
    v.expect(s1.get("steps") == s2.get("steps") and len(t1) == len(t2) and worst <= PSI_TOL_DEG,
             f"the same run: {s1.get('steps')} and {s2.get('steps')} steps, largest |ΔΨ| over the run "
             f"{worst:.3g} deg (step {at}; <= {PSI_TOL_DEG:g})")
    v.fig("telemetry_identical", open(os.path.join(a.dir, first, "out", "telemetry.csv"), "rb").read() ==
          open(os.path.join(a.dir, second, "out", "telemetry.csv"), "rb").read() if t1 and t2 else False)
    v.summary.append(f"Ψ0 {s1.get('psi0_deg')!r}, final {s1.get('psi_final_deg')!r} / "
                     f"{s2.get('psi_final_deg')!r} (Δ {v.figures['psi_final_deg_difference']:.2g})")


def over_the_veth(v, cnt, label0, label1, name, steps):
    """Both sides sent at least one datagram per step over the veth during a run."""
    c0, c1 = cnt.get(label0, {}), cnt.get(label1, {})
    n = {sd: c1.get(sd, {}).get("tx", (0, 0))[0] - c0.get(sd, {}).get("tx", (0, 0))[0]
         for sd in ("board", "ground")}
    v.fig(f"{name}_packets_board_to_ground", n["board"])
    v.fig(f"{name}_packets_ground_to_board", n["ground"])
    v.expect(steps > 0 and n["board"] >= steps and n["ground"] >= steps,
             f"{name}: the run went over the veth (192.0.2.1 <-> 192.0.2.2): {n['board']} packets "
             f"board -> ground, {n['ground']} ground -> board for {steps} steps")


def check_cross(v, a, cfg):
    for n in ("aarch64", "native"):
        lockstep_part(v, a, n)
    cnt = check_escaped(v, a)
    procs = read_procs(a.dir)
    board_ns, _ = namespaces(a.dir)
    pa, pn = procs.get("task_aarch64", {}), procs.get("task_native", {})
    v.expect(os.path.basename(pa.get("exe", "")) == "qemu-aarch64" and pa.get("machine") == "AArch64"
             and pa.get("netns") == board_ns,
             f"the first task was the aarch64 acs_task under qemu-aarch64 in {board_ns} (exe "
             f"{pa.get('exe')}, program {pa.get('program')} {pa.get('machine')}, namespace {pa.get('netns')})")
    v.expect(pn.get("machine") == "Advanced_Micro_Devices_X86-64" and pn.get("netns") == board_ns,
             f"the second task was the native acs_task in {board_ns} ({pn.get('program')} {pn.get('machine')}, "
             f"namespace {pn.get('netns')})")
    for n, (l0, l1) in (("aarch64", ("before", "aarch64_done")), ("native", ("aarch64_done", "after"))):
        over_the_veth(v, cnt, l0, l1, n, summary(os.path.join(a.dir, n, "out")).get("steps", 0))
    psi_compare(v, a, "aarch64", "native")
    for n in ("aarch64", "native"):
        s = summary(os.path.join(a.dir, n, "out"))
        if s:
            v.fig(f"{n}_sim_wall_s", s.get("wall_s"))
            v.fig(f"{n}_rtt_p50_us", s["dds"]["round_trip_p50_s"] * 1e6)
    f = v.figures
    if "aarch64_sim_wall_s" in f and "native_sim_wall_s" in f:
        v.summary.append(f"runs {f['aarch64_sim_wall_s']:.1f} s (qemu) / {f['native_sim_wall_s']:.1f} s, "
                         f"rtt p50 {f.get('aarch64_rtt_p50_us', 0):.0f} / {f.get('native_rtt_p50_us', 0):.0f} µs")


def guid_prefix_of(cert_pem):
    """The first 6 bytes of the GUID prefix DDS Security derives from a certificate (DDS
    Security 1.1 §9.3.3: bit 47 set, then the first 47 bits of SHA-256 of the DER subject), hex."""
    import base64
    import hashlib
    der = base64.b64decode("".join(x for x in open(cert_pem).read().splitlines()
                                   if x and not x.startswith("-----")))

    def tlv(i):
        n, j = der[i + 1], i + 2
        if n & 0x80:
            k = n & 0x7F
            n, j = int.from_bytes(der[j:j + k], "big"), j + k
        return der[i], j, j + n
    _, cert, _ = tlv(0)
    _, i, end = tlv(cert)  # tbsCertificate
    fields = []
    while i < end:
        tag, _, nxt = tlv(i)
        fields.append((tag, i, nxt))
        i = nxt
    if fields[0][0] == 0xA0:  # [0] version
        fields = fields[1:]
    _, s0, s1 = fields[4]  # serialNumber, signature, issuer, validity, subject
    h = hashlib.sha256(der[s0:s1]).digest()
    return ((1 << 47) | (int.from_bytes(h[:6], "big") >> 1)).to_bytes(6, "big").hex()


def check_secure(v, a, cfg):
    plain = lockstep_part(v, a, "plain", health_at_end=True)
    secure = lockstep_part(v, a, "secure", health_at_end=True)
    cnt = check_escaped(v, a)
    ex = read_exits(a.dir)
    for n, (l0, l1) in (("plain", ("before", "plain_done")), ("secure", ("plain_done", "after"))):
        over_the_veth(v, cnt, l0, l1, n, summary(os.path.join(a.dir, n, "out")).get("steps", 0))
    if plain is not None and secure is not None:
        psi_compare(v, a, "plain", "secure")

    # The captures on the veth: plain text on the plain bus, none on the secure one (beyond the
    # participant announcements and the authentication handshake, which DDS Security sends in
    # clear: certificates and the signed permissions documents, whose grants name the topics).
    caps = {}
    for n in ("plain", "secure"):
        p = os.path.join(a.dir, f"cap_{n}.json")
        caps[n] = json.load(open(p)) if os.path.exists(p) else {}
    cp, cs = caps["plain"], caps["secure"]
    if not v.expect(cp and cs, "both captures on the veth present (cap_plain.json, cap_secure.json)"):
        return
    type_name = "acs::msg::SensorSample"
    for n, c in (("plain", cp), ("secure", cs)):
        v.fig(f"capture_{n}_udp", c["udp"])
        v.fig(f"capture_{n}_kernel_drops", c["kernel_drops"])
        v.fig(f"capture_{n}_classes", c["classes"])
        v.fig(f"capture_{n}_needles", {k: x["by_class"] for k, x in c["needles"].items()})
    rtps = lambda c: sum(x for k, x in c["classes"].items() if k != "not_rtps")  # noqa: E731
    pl_user, pl_needle = cp["classes"].get("user_data", 0), cp["needles"].get(a.needle, {}).get("total", 0)
    pl_type = cp["needles"].get(type_name, {}).get("total", 0)
    v.expect(pl_user >= 1000 and pl_needle > 0 and pl_type > 0 and cp["classes"].get("srtps", 0) == 0,
             f"plain bus: the plaintext is on the wire: {pl_user} plain sample datagrams of {cp['udp']}, "
             f"{a.needle!r} in {pl_needle}, {type_name!r} in {pl_type}, 0 protected ({cp['classes'].get('srtps', 0)})")
    srtps, total = cs["classes"].get("srtps", 0), rtps(cs)
    se_needle = cs["needles"].get(a.needle, {})
    se_type = cs["needles"].get(type_name, {}).get("total", 0)
    outside_handshake = {k: x for k, x in se_needle.get("by_class", {}).items() if k != "handshake"}
    v.fig("capture_secure_protected_fraction", srtps / max(total, 1))
    v.expect(total >= 1000 and srtps >= 0.95 * total and cs["classes"].get("user_data", 0) == 0,
             f"secure bus: encrypted on the wire: {srtps} of {total} RTPS datagrams protected whole "
             f"(SRTPS), {cs['classes'].get('user_data', 0)} plain sample datagrams")
    v.expect(se_type == 0 and not outside_handshake,
             f"secure bus: no plaintext: {type_name!r} in {se_type} datagrams; {a.needle!r} in "
             f"{se_needle.get('total', 0)} ({se_needle.get('by_class', {})}), allowed in the "
             f"authentication handshake only (the signed permissions document)")
    v.summary.append(f"capture plain {cp['udp']} (user data {pl_user}, {a.needle} {pl_needle}), secure "
                     f"{cs['udp']} ({100 * srtps / max(total, 1):.1f} % SRTPS, {a.needle} "
                     f"{se_needle.get('total', 0)} in handshake, type name {se_type})")

    # The pins with real addresses: the participant at the board's address carries the
    # controller's certificate-derived prefix that acs_sim pins, the one at the ground's the
    # actuator's that acs_task pins; nothing was refused.
    want = {n: guid_prefix_of(os.path.join(a.pki, n, "cert.pem")) for n in ("controller", "actuator", "operator")}
    v.fig("guid_prefixes", want)
    pb = set(cs.get("prefixes", {}).get("192.0.2.1", {}))
    pg = set(cs.get("prefixes", {}).get("192.0.2.2", {}))
    v.expect(pb == {want["controller"]} and want["actuator"] in pg and pg <= {want["actuator"], want["operator"]},
             f"secure bus: every datagram from 192.0.2.1 carries the controller's prefix {want['controller']} "
             f"({sorted(pb)}); those from 192.0.2.2 the actuator's {want['actuator']} (and the operator's "
             f"{want['operator']}): {sorted(pg)}")
    v.expect(want["controller"] not in set(cp.get("prefixes", {}).get("192.0.2.1", {})),
             "plain bus: the board's participant does not carry the certificate prefix (control)")
    task, _ = task_line(os.path.join(a.dir, "secure", "task.log"))
    pins = {k: task.get(k) for k in ("refused_by_pin", "refused_writers", "samples_refused_by_pin",
                                     "sample_writers_refused")}
    v.fig("task_pins", pins)
    v.expect(all(x == 0 for x in pins.values()),
             f"the task's pins refused nothing from the real actuator and operator: {pins}")
    sec = summary(os.path.join(a.dir, "secure", "out")).get("dds", {}).get("security", {})
    v.fig("sim_security", sec)
    v.expect(sec.get("profile") == "secure" and sec.get("pinned_controller_prefix") == want["controller"]
             and sec.get("torques_refused_sender") == 0 and sec.get("torque_writers_refused") == 0
             and sec.get("task_commands_refused_sender") == 0,
             f"the simulator pinned the controller {sec.get('pinned_controller_prefix')} (= "
             f"{want['controller']}) and refused nothing: torques {sec.get('torques_refused_sender')}, "
             f"writers {sec.get('torque_writers_refused')}, commands {sec.get('task_commands_refused_sender')}")

    # The consoles, from ground, after each run (the task still running).
    c = {k: ex.get(f"{k}.exit") for k in ("ctl_plain_bus", "ctl_plain", "ctl_secure", "ctl_secure_xml")}
    v.fig("console_exits", c)
    v.expect(c["ctl_plain_bus"] == 0, f"control: the plain console answered by the plain task ({c['ctl_plain_bus']})")
    v.expect(c["ctl_plain"] == 3, f"a plain participant does not discover the secure task: acs_ctl "
                                  f"health exit {c['ctl_plain']} (3: no answer)")
    v.expect(c["ctl_secure"] == 0, f"authenticated across the link: acs_ctl --security (operator) health "
                                   f"exit {c['ctl_secure']}")
    v.expect(c["ctl_secure_xml"] == 0, f"the secure board XML alone (ACS_IDENTITY=operator, no --security): "
                                       f"exit {c['ctl_secure_xml']}")
    v.summary.append(f"consoles plain {c['ctl_plain']}, secure {c['ctl_secure']}; pins refused "
                     f"{pins.get('samples_refused_by_pin')}/{pins.get('refused_by_pin')}/"
                     f"{sec.get('torques_refused_sender')}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", required=True)
    ap.add_argument("--kind", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--fault", default="none")
    ap.add_argument("--fault-side", default="both")
    ap.add_argument("--loss-pct", type=float, default=0.0)
    ap.add_argument("--fault-s", type=float, default=0.0)
    ap.add_argument("--duration", type=float, default=0.0)
    ap.add_argument("--rate", default="12kbit")
    ap.add_argument("--wall-s", type=float, default=0.0)
    ap.add_argument("--attempt", type=int, default=1)
    ap.add_argument("--needle", default="acs_SensorSample")
    ap.add_argument("--pki", default="")
    a = ap.parse_args()
    with open(a.config, "rb") as f:
        cfg = tomllib.load(f)
    v = Verdict(a.case)
    print(f"check {a.case} ({a.dir}):")
    {"realtime": check_realtime, "rtt": check_rtt, "lockstep_loss": check_lockstep_loss,
     "netem": check_netem, "cross": check_cross, "secure": check_secure}[a.kind](v, a, cfg)
    failed = v.failed()
    verdict = "passed" if not failed and v.checks else "failed"
    # Checks failed while the machine itself stalled (stall_monitor.py) for a quarter of the
    # sample timeout or more: the run tells nothing about the link; case.sh runs it again once.
    ev = read_events(a.dir)
    stalls = [x for x in read_stalls(a.dir)
              if ev and x[1] >= ev.get("task_start", [0])[0] and x[0] <= ev.get("task_end", [1e300])[0]]
    worst = max((s1 - s0 for s0, s1 in stalls), default=0.0)
    timeout = cfg["executive"]["sample_timeout_s"]
    if failed and worst >= 0.25 * timeout:
        why = f"the machine stalled {worst:.2f} s (stall monitor) during the run"
        if a.attempt == 1:
            verdict = "inconclusive"
        failed = failed + [why]
    v.fig("wall_s", a.wall_s)
    v.fig("attempt", a.attempt)
    prev = os.path.join(a.dir + ".attempt1", "result.json")
    if a.attempt > 1 and os.path.exists(prev):
        p = json.load(open(prev))
        v.summary.append(f"attempt 2 (attempt 1 inconclusive: {p['failures'][-1]})")
    res = {"case": a.case, "verdict": verdict, "summary": "; ".join(v.summary), "figures": v.figures,
           "checks": [{"ok": ok, "what": w} for ok, w in v.checks], "failures": failed}
    with open(os.path.join(a.dir, "result.json"), "w") as f:
        json.dump(res, f, indent=2, allow_nan=True)
    print(f"figures: {json.dumps(v.figures, allow_nan=True)}")
    print(f"{a.case}: {verdict.upper()} ({len(v.checks) - len(failed)}/{len(v.checks)} checks; "
          f"{res['summary']}; {a.wall_s:.0f} s)")
    return {"passed": 0, "inconclusive": 3}.get(verdict, 1)


if __name__ == "__main__":
    sys.exit(main())
