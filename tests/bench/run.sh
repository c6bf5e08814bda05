#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The one benchmark command (issue 6; docs/performance.md): builds in Release and measures,
# in one run, the flight core, the simulator, the loopback, real time and memory, beside the
# traditional peers (the Lyapunov law on Euler's equations, the IPOPT terminal reorientation).
#   tests/bench/run.sh     BUILD_DIR (default build-bench/), RT_SECONDS (30 per real-time case),
#                          RT_PRIORITY (80: the flight configuration's SCHED_FIFO priority),
#                          RT_LOAD_MAX, RT_SETTLE_S (the quiet-machine check, below),
#                          LOOPBACK_TRANSPORTS ("udp shm")
# Four real-time cases of RT_SECONDS each, two loopback transports, and waits for the load to
# settle before the timed parts: see docs/performance.md for the measured duration.
# Writes $BUILD_DIR/bench/results.json and prints one table. Not part of ctest (a benchmark).
# DDS only on 127.0.0.1 (config/cyclonedds-loopback.xml; shared memory through a private
# iox-roudi, sim/with-roudi.sh), domains 150..199.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${BUILD_DIR:-$root/build-bench}
out=$build/bench
raw=$out/raw
rt_seconds=${RT_SECONDS:-30}
export CYCLONEDDS_URI="file://$root/config/cyclonedds-loopback.xml"
cd "$root"
rm -rf "$raw"
mkdir -p "$raw"

pids=()
cleanup() {
  for p in "${pids[@]:-}"; do
    [ -n "$p" ] && kill -TERM "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT
log() { echo "bench: $*" >&2; }
t_start=$SECONDS

# --- build (Release) ---
"$root/tests/install-deps.sh"
log "configure and build $build (Release, -j2)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$raw/cmake.log"
cmake --build "$build" -j2 --target bench_core count_core_steps count_executive_cycles bench_reorientation \
  ipopt_reorientation acs_sim acs_task acs_task_probe dds_echo >"$raw/build.log"
bin=$build
t_built=$SECONDS

# --- core: ns/step (Google Benchmark), instructions and FLOPs/step (callgrind) ---
# The timed figures want a quiet machine: wait up to RT_SETTLE_S (90) for the 1-minute load
# average to fall to RT_LOAD_MAX (default 0.5 per core), then record it and the CPU use of 5 s
# (tests/bench/machine_state.py); a case that starts busier is marked "not comparable".
load_max=${RT_LOAD_MAX:-$(python3 -c "import os; print(0.5 * os.cpu_count())")}
python3 "$root/tests/bench/machine_state.py" "$load_max" "${RT_SETTLE_S:-90}" >"$raw/core.before.json"
log "core: Google Benchmark (5 repetitions)"
"$bin/tests/bench/bench_core" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$raw/bench_core.json" --benchmark_out_format=json >"$raw/bench_core.txt" 2>&1
callgrind() {  # mode calls toggle -> raw/cg.<mode>.out
  valgrind --tool=callgrind --dump-instr=yes --dump-line=no --compress-strings=no \
    --compress-pos=no --toggle-collect="$3" --callgrind-out-file="$raw/cg.$1.out" \
    "$bin/tests/bench/count_core_steps" "$1" "$2" >"$raw/cg.$1.log" 2>&1
  python3 "$root/tests/bench/flops.py" "$raw/cg.$1.out" "$2" >"$raw/flops.$1.json"
}
log "core: callgrind (instructions and floating-point operations per call)"
callgrind stabilize 10000 'acs::Controller::step*'
callgrind lyapunov 10000 'acs::Controller::step*'
callgrind preposition 10000 'acs::Controller::step*'
callgrind reorient 10000 'acs::Controller::step*'
callgrind plan 1000 'acs::ReorientationPlan::build*'

# --- the executive's own cost per lockstep cycle (in-memory bus), beside the controller ---
log "executive: callgrind (the lockstep cycle, the controller within it, the executive alone)"
for part in cycle:'acs::task::Executive::lockstep_cycle*' step:'acs::Controller::step*'; do
  valgrind --tool=callgrind --toggle-collect="${part#*:}" --callgrind-out-file="$raw/cg.exec_${part%%:*}.out" \
    "$bin/tests/bench/count_executive_cycles" 10000 >"$raw/cg.exec_${part%%:*}.log" 2>&1
done
# Nested toggles switch collection off again inside the controller and the in-memory bus's
# ports (they are called only from within the cycle): what is left is the executive's own.
own=(--toggle-collect='acs::task::Executive::lockstep_cycle*' --toggle-collect='acs::Controller::step*')
for f in take_samples take_commands write_torque write_health writer_alive sample_writers_alive \
    torque_readers_matched; do
  own+=(--toggle-collect="acs::task::InMemoryBus::$f*")
done
valgrind --tool=callgrind "${own[@]}" --callgrind-out-file="$raw/cg.exec_own.out" \
  "$bin/tests/bench/count_executive_cycles" 10000 >"$raw/cg.exec_own.log" 2>&1

# --- the terminal reorientation: analytic planner vs IPOPT ---
log "planner vs IPOPT (Google Benchmark) and both manoeuvres' torque energy"
"$bin/tests/bench/bench_reorientation" --benchmark_repetitions=3 \
  --benchmark_out="$raw/bench_reorientation.json" --benchmark_out_format=json \
  >"$raw/bench_reorientation.txt" 2>&1
"$bin/tests/bench/ipopt_reorientation" >"$raw/ipopt.json" 2>"$raw/ipopt.log"

# --- simulator and the two laws on the same truth (in-process) ---
log "simulator: Example 1 in-process (3 runs), and both laws on example1 / realistic"
for i in 1 2 3; do
  "$bin/sim/app/acs_sim" --scenario config/scenarios/example1.toml --out "$raw/sim$i" \
    --quiet --no-plots
done
for s in example1 example1-lyapunov realistic realistic-lyapunov; do
  "$bin/sim/app/acs_sim" --scenario "config/scenarios/$s.toml" --out "$raw/law.$s" --quiet --no-plots
done

# --- loopback: lockstep cycles/s and round trip beside raw Cyclone DDS ---
base=$(( 150 + $$ % 20 ))   # domains base .. base+9, all within 150..199
log "loopback: acs_task and raw DDS in lockstep (Example 1, 15 001 cycles each)"
python3 "$root/tests/bench/machine_state.py" "$load_max" "${RT_SETTLE_S:-90}" >"$raw/loopback.before.json"
DOMAIN_BASE=$base "$root/tests/bench/loopback_bench.sh" "$bin" 1500 "$raw/loopback.json" \
  >"$raw/loopback.txt"

# --- real time: wake-up lateness at 100 Hz, normal scheduling and the flight configuration,
# each unloaded and with the other core busy (tests/bench/realtime.sh) ---
log "real time: acs_task at 100 Hz, four cases of ${rt_seconds} s (tests/bench/realtime.sh)"
RT_SECONDS=$rt_seconds DOMAIN_BASE=$((base + 6)) "$root/tests/bench/realtime.sh" "$bin" "$raw/rt" \
  >"$raw/realtime.txt" || log "real time: tests/bench/realtime.sh reported a problem ($raw/realtime.txt)"

# --- memory: heap after init (the task's mallinfo2) and allocations after warm-up (probe) ---
log "memory: allocation probe on the control thread (lockstep, 300 warm-up cycles)"
"$bin/tests/integration/acs_task_probe" --config config/acs.toml --lockstep \
  --domain $((base + 4)) --alloc-probe-warmup 300 >"$raw/probe.log" 2>&1 &
ppid=$!
pids+=("$ppid")
"$bin/sim/app/acs_sim" --scenario config/scenarios/example1.toml --controller dds-lockstep \
  --domain $((base + 4)) --out "$raw/probe" --quiet --no-plots
kill -TERM "$ppid"; wait "$ppid" || true

# --- assemble results.json and print the table ---
python3 - "$raw" "$out/results.json" "$((t_built - t_start))" "$((SECONDS - t_built))" <<'PY'
import json, math, os, platform, re, statistics, subprocess, sys
raw, dst, build_s, run_s = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
J = lambda p: json.load(open(os.path.join(raw, p)))
def gb(path, name, agg="median", key="real_time"):
    for b in J(path)["benchmarks"]:
        if b.get("run_name", b["name"]) == name and b.get("aggregate_name", "") == agg:
            unit = {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
            return b[key] * unit, b
    raise KeyError(name)
def cg(mode, calls):
    text = open(os.path.join(raw, f"cg.{mode}.out")).read()
    tot = int(re.search(r"^(?:summary|totals): (\d+)", text, re.M).group(1))
    return tot / calls
def flops(mode): return J(f"flops.{mode}.json")
res = {}
res["machine"] = {
    "cpu": next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?"),
    "cores": os.cpu_count(), "kernel": platform.release(),
    "compiler": subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0],
    "load_avg_at_end": os.getloadavg()}
core = {}
for key, bm, mode, calls in [("step_stabilize", "BM_StepStabilizeGroundStation", "stabilize", 10000),
                             ("step_stabilize_lyapunov", "BM_StepStabilizeGroundStationLyapunov", "lyapunov", 10000),
                             ("step_preposition", "BM_StepPreposition", "preposition", 10000),
                             ("step_reorient", "BM_StepReorient", "reorient", 10000),
                             ("plan_build", "BM_PlanBuild", "plan", 1000)]:
    ns, _ = gb("bench_core.json", bm)
    f = flops(mode)
    core[key] = {"ns": ns, "instructions": cg(mode, calls), "flops": f["flops_per_call"],
                 "fp_instructions": f["fp_instr_per_call"], "libm_flops": f["libm_flops_per_call"]}
res["core"] = core
res["machine_before_core"] = J("core.before.json")
# count_executive_cycles runs 10 000 + 10 cycles; within a cycle the executive takes from and
# writes to the in-memory bus, so its figure includes the bus's takes and writes.
ex_cycles = 10010
ex_cycle, ex_step = cg("exec_cycle", ex_cycles), cg("exec_step", ex_cycles)
ex_own = cg("exec_own", ex_cycles)
res["executive"] = {"cycle_instructions": ex_cycle, "controller_instructions": ex_step,
                    "executive_instructions": ex_own, "in_memory_bus_instructions": ex_cycle - ex_step - ex_own,
                    "executive_and_bus_instructions": ex_cycle - ex_step}
plan_ns, _ = gb("bench_reorientation.json", "BM_AnalyticPlanBuild")
ip_ns, ipb = gb("bench_reorientation.json", "BM_IpoptSolveWarm/100/iterations:5/manual_time")
ipc_ns, ipcb = gb("bench_reorientation.json", "BM_IpoptSolveCold/100/iterations:5/manual_time")
ipo = J("ipopt.json")
res["reorientation"] = {"analytic_plan_ns": plan_ns, "ipopt_warm_ns": ip_ns, "ipopt_cold_ns": ipc_ns,
                        "speedup_warm": ip_ns / plan_ns, "speedup_cold": ipc_ns / plan_ns,
                        "ipopt_iterations_warm": ipb.get("ipopt_iterations"),
                        "ipopt_iterations_cold": ipcb.get("ipopt_iterations"), "ipopt": ipo,
                        "analytic_energy": ipo["analytic_energy"], "optimal_energy": ipo["numerical_energy_replay"],
                        "analytic_extra_energy_pct": 100.0 * (ipo["energy_ratio_analytic_over_numerical"] - 1.0)}
speeds = [J(f"sim{i}/summary.json")["sim_speed"] for i in (1, 2, 3)]
res["simulator"] = {"example1_sim_s_per_wall_s_median": statistics.median(speeds), "runs": speeds,
                    "example1_in_process_wall_s_median": statistics.median(
                        [J(f"sim{i}/summary.json")["simulated_s"] / v for i, v in zip((1, 2, 3), speeds)])}
def law(s):
    d = J(f"law.{s}/summary.json")
    rows = list(open(os.path.join(raw, f"law.{s}/telemetry.csv")))
    hdr = rows[0].strip().split(","); i_t = hdr.index("t_s"); i_p = hdr.index("psi_deg")
    late = [float(r.split(",")[i_p]) for r in rows[1:] if float(r.split(",")[i_t]) > d["duration_s"] - 500.0]
    return {"settle_s": d["settle_time_s"], "peak_torque_Nm": d["max_torque_Nm"], "energy": d["torque_energy"],
            "final_psi_deg": d["psi_final_deg"], "saturated_steps": d["saturated_steps"],
            "late_rms_psi_deg": math.sqrt(sum(p * p for p in late) / len(late)), "late_max_psi_deg": max(late)}
res["laws"] = {s: law(s) for s in ("example1", "example1-lyapunov", "realistic", "realistic-lyapunov")}
res["loopback"] = J("loopback.json")
res["machine_before_loopback"] = J("loopback.before.json")
rt = J("rt/realtime.json")["cases"]
res["realtime_100hz"] = rt
pl = open(os.path.join(raw, "probe.log")).read()
m = re.search(r"alloc_probe: allocations=(\d+) project=(\d+) cyclone=(\d+)", pl)
res["memory"] = {"rss_kib_after_start": rt["normal.unloaded"]["rss_kib_after_start"],
                 "rss_kib_after_start_flight": rt["flight.unloaded"]["rss_kib_after_start"],
                 "heap_after_init_bytes": rt["normal.unloaded"]["heap_after_init_bytes"],
                 "control_thread_allocations_after_warmup": int(m.group(1)) if m else None,
                 "of_which_project": int(m.group(2)) if m else None,
                 "of_which_cyclone": int(m.group(3)) if m else None}
res["timing"] = {"build_s": build_s, "measure_s": run_s}
json.dump(res, open(dst, "w"), indent=1)

c, L, r, lb = res["core"], res["laws"], res["reorientation"], res["loopback"]
print(f"{'':44s} {'ns/call':>9s} {'instr':>8s} {'FLOPs':>7s} {'instr/FLOP':>10s}")
for k, name in [("step_stabilize", "Controller::step STABILIZE (paper, Thm 1)"),
                ("step_stabilize_lyapunov", "Controller::step STABILIZE (Lyapunov peer)"),
                ("step_preposition", "Controller::step STABILIZE, preposition policy"),
                ("step_reorient", "Controller::step REORIENT (Thm 2)"), ("plan_build", "ReorientationPlan::build")]:
    v = c[k]
    print(f"{name:44s} {v['ns']:9.0f} {v['instructions']:8.0f} {v['flops']:7.0f} {v['instructions'] / v['flops']:10.2f}")
print(f"Lyapunov / paper instructions per step: {c['step_stabilize_lyapunov']['instructions'] / c['step_stabilize']['instructions']:.3f}")
print(f"terminal reorientation: analytic plan {r['analytic_plan_ns']:.0f} ns, IPOPT warm {r['ipopt_warm_ns'] / 1e6:.1f} ms "
      f"({r['speedup_warm']:.0f}x), cold {r['ipopt_cold_ns'] / 1e6:.1f} ms ({r['speedup_cold']:.0f}x)")
print(f"  torque energy: analytic {r['analytic_energy']:.4g}, optimal (IPOPT) {r['optimal_energy']:.4g} N^2m^2s: "
      f"analytic costs {r['analytic_extra_energy_pct']:.1f} % more")
print(f"{'law / scenario':28s} {'settle s':>9s} {'peak N m':>9s} {'energy':>9s} {'late rms deg':>12s} {'late max deg':>12s}")
for s, v in L.items():
    st = f"{v['settle_s']:.1f}" if v["settle_s"] is not None else "-"
    print(f"{s:28s} {st:>9s} {v['peak_torque_Nm']:9.4g} {v['energy']:9.4g} {v['late_rms_psi_deg']:12.3g} {v['late_max_psi_deg']:12.3g}")
print(f"simulator: Example 1 in-process {res['simulator']['example1_sim_s_per_wall_s_median']:.0f} simulated s per wall s "
      f"({res['simulator']['example1_in_process_wall_s_median']:.3f} s wall, through the task's executive)")
ex = res["executive"]
print(f"executive (lockstep cycle on the in-memory bus): {ex['cycle_instructions']:.0f} instructions per cycle: "
      f"controller {ex['controller_instructions']:.0f}, executive {ex['executive_instructions']:.0f}, "
      f"in-memory bus takes and writes {ex['in_memory_bus_instructions']:.0f}")
print(f"loopback lockstep over UDP: {lb['acs_task_cycles_per_s']:.0f} cycles/s; round trip p50/p99 acs_task {lb['acs_task_p50_us']:.1f}/{lb['acs_task_p99_us']:.1f} us, "
      f"raw DDS {lb['raw_dds_p50_us']:.1f}/{lb['raw_dds_p99_us']:.1f} us, ratio p50 {lb['ratio_p50']:.2f}")
for lbl in ("raw_udp", "task_udp", "raw_shm", "task_shm"):
    if lbl in lb:
        v = lb[lbl]
        st = ", ".join(f"{k} {x['p50']:.1f}" for k, x in v["stages_us"].items())
        print(f"  {lbl:8s} p50 {v['p50_us']:.1f} us, p99 {v['p99_us']:.1f} us, {v['cycles_per_s']:.0f} cycles/s; stages p50 (us): {st}")
for label, v in rt.items():
    b = v["machine_before"]
    note = "" if v["comparable"] else (" NOT COMPARABLE: " + ("the configuration was not in effect"
            if not v["configuration_in_effect"] else f"busy machine before the case"))
    print(f"real time 100 Hz {label:16s}: wake-up lateness p50 {v['p50_us']:.0f} us, p99 {v['p99_us']:.0f} us, max {v['max_us']:.0f} us "
          f"({v['ticks']} ticks, slips {v['cycle_slips']}; {v['sched_policy']}, VmLck {v['vmlck_kib']} KiB; "
          f"load avg before {b['load_avg_1min']:.2f}, busy {100 * b['busy_fraction_5s']:.0f} %){note}")
mm = res["memory"]
print(f"memory: RSS after start {mm['rss_kib_after_start']} KiB (flight configuration, locked: {mm['rss_kib_after_start_flight']} KiB), heap in use after init {mm['heap_after_init_bytes']} B, "
      f"control-thread allocations after warm-up {mm['control_thread_allocations_after_warmup']} "
      f"(project {mm['of_which_project']}, Cyclone {mm['of_which_cyclone']})")
core_quiet = res["machine_before_core"]["comparable"]
# A busy machine makes the round trip faster here (its cores never idle): not comparable.
loop_quiet = res["machine_before_loopback"]["comparable"]
fl_u, fl_l = rt["flight.unloaded"], rt["flight.loaded"]
best_cps = max(lb[k]["cycles_per_s"] for k in ("task_udp", "task_shm") if k in lb)
# (aim, met, measured, comparable): a figure taken on a busy machine, or with the flight
# configuration not in effect, is reported as not comparable instead of met or missed.
aims = [
    ("Controller::step STABILIZE (paper's law, ground station) <= 1500 instructions",
     c["step_stabilize"]["instructions"] <= 1500, f"{c['step_stabilize']['instructions']:.0f}", True),
    ("Controller::step STABILIZE (paper's law, ground station) <= 150 ns (quiet machine)",
     c["step_stabilize"]["ns"] <= 150, f"{c['step_stabilize']['ns']:.0f} ns", core_quiet),
    ("paper's law at or below the Lyapunov law in instructions/step",
     c["step_stabilize"]["instructions"] <= c["step_stabilize_lyapunov"]["instructions"],
     f"{c['step_stabilize']['instructions']:.0f} vs {c['step_stabilize_lyapunov']['instructions']:.0f}", True),
    ("analytic planner >= 10 000x faster than IPOPT (warm start)", r["speedup_warm"] >= 1e4,
     f"{r['speedup_warm']:.0f}x", core_quiet),
    ("lockstep loopback >= 15 000 cycles/s (the faster transport)", best_cps >= 15000,
     f"{best_cps:.0f} (UDP {lb['acs_task_cycles_per_s']:.0f}" +
     (f", shared memory {lb['task_shm']['cycles_per_s']:.0f})" if "task_shm" in lb else ")"), loop_quiet),
    ("lockstep round trip p50 within 1.1x raw DDS (UDP)", lb["ratio_p50"] <= 1.1, f"{lb['ratio_p50']:.2f}x", loop_quiet),
    ("p99 wake-up lateness <= 200 us unloaded, flight configuration", fl_u["p99_us"] <= 200.0,
     f"{fl_u['p99_us']:.0f} us (normal scheduling {rt['normal.unloaded']['p99_us']:.0f} us)", fl_u["comparable"]),
    ("p99 wake-up lateness <= 1 ms, other core loaded, flight configuration", fl_l["p99_us"] <= 1000.0,
     f"{fl_l['p99_us']:.0f} us (normal scheduling {rt['normal.loaded']['p99_us']:.0f} us)", fl_l["comparable"]),
    ("executive under 500 instructions per cycle beside the controller",
     ex["executive_instructions"] < 500,
     f"{ex['executive_instructions']:.0f} (with the in-memory bus's takes and writes {ex['executive_and_bus_instructions']:.0f})", True),
    # 0.039 s: Example 1 in-process before the executive ran in it (38 404 simulated s per wall s,
    # the quiet-machine run of 2026-12-14); the aim is at most 1.5x that.
    ("Example 1 in-process within 1.5x of 0.039 s wall", res["simulator"]["example1_in_process_wall_s_median"] <= 1.5 * 0.039,
     f"{res['simulator']['example1_in_process_wall_s_median']:.3f} s", True),
    ("zero allocations on the control thread after warm-up, Cyclone included",
     mm["control_thread_allocations_after_warmup"] == 0,
     f"{mm['control_thread_allocations_after_warmup']} (project {mm['of_which_project']}, Cyclone {mm['of_which_cyclone']})", True),
]
res["aims"] = [{"aim": a, "met": bool(m) if comp else None, "measured": v, "comparable": bool(comp)}
               for a, m, v, comp in aims]
json.dump(res, open(dst, "w"), indent=1)
for a, m, v, comp in aims:
    verdict = ("met   " if m else "MISSED") if comp else "not comparable (busy machine or configuration not in effect):"
    print(f"aim {verdict} {a}: {v}")
print(f"machine: {res['machine']['cpu']}, {res['machine']['cores']} cores; build {build_s} s, measurements {run_s} s; "
      f"written {dst}")
PY
