#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The one benchmark command (issue 6; docs/performance.md): builds in Release and measures,
# in one run, the flight core, the simulator, the loopback, real time and memory, beside the
# traditional peers (the Lyapunov law on Euler's equations, the IPOPT terminal reorientation).
#   tests/bench/run.sh     BUILD_DIR (default build-bench/), RT_SECONDS (30), RT_PRIORITY (0)
# About 2 min of measurements after the build (measured: 135 s, and 485 s for a fresh build on
# the shared 2-core machine; 10 min 23 s in all).
# Writes $BUILD_DIR/bench/results.json and prints one table. Not part of ctest (a benchmark).
# DDS only on 127.0.0.1 (config/cyclonedds-loopback.xml), domains 150..199.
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
base=$(( 150 + $$ % 20 ))   # domains base .. base+5, all within 150..199
log "loopback: acs_task and raw DDS in lockstep (Example 1, 15 001 cycles each)"
DOMAIN_BASE=$base "$root/tests/bench/loopback_bench.sh" "$bin" 1500 "$raw/loopback.json" \
  >"$raw/loopback.txt"

# --- real time: wake-up lateness at 100 Hz, unloaded and with the other core busy ---
# RT_PRIORITY (default 0, the shipped configuration: normal scheduling) sets
# [executive] realtime_priority, e.g. RT_PRIORITY=80 for SCHED_FIFO where permitted.
sed -e 's/^rate_hz = 10.0 .*/rate_hz = 100.0/' \
  -e "s/^realtime_priority = 0 .*/realtime_priority = ${RT_PRIORITY:-0}/" config/acs.toml \
  >"$raw/acs-100hz.toml"
grep -q '^rate_hz = 100.0' "$raw/acs-100hz.toml"
grep -q "^realtime_priority = ${RT_PRIORITY:-0}\$" "$raw/acs-100hz.toml"
sed -e "s|^controller_config = .*|controller_config = \"$raw/acs-100hz.toml\"|" \
  -e 's/^name = .*/name = "example1-100hz"/' config/scenarios/example1.toml >"$raw/example1-100hz.toml"
pin_task=() pin_other=()
if command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ]; then
  pin_task=(taskset -c 0) pin_other=(taskset -c 1)
fi
realtime() {  # label domain load(0|1)
  local label=$1 domain=$2 load=$3 loadpid=""
  "${pin_task[@]}" "$bin/src/task/acs_task" --config "$raw/acs-100hz.toml" --domain "$domain" \
    >"$raw/rt.$label.task.log" 2>&1 &
  local tpid=$!
  pids+=("$tpid")
  if [ "$load" = 1 ]; then  # a bounded busy loop on the other core, stopped below
    "${pin_other[@]}" bash -c "end=\$((SECONDS + $rt_seconds + 15)); while [ \$SECONDS -lt \$end ]; do :; done" &
    loadpid=$!
    pids+=("$loadpid")
  fi
  sleep 2
  grep VmRSS "/proc/$tpid/status" | awk '{print $2}' >"$raw/rt.$label.rss_kib"
  "${pin_other[@]}" "$bin/sim/app/acs_sim" --scenario "$raw/example1-100hz.toml" \
    --controller dds-realtime --domain "$domain" --duration "$rt_seconds" \
    --out "$raw/rt.$label" --quiet --no-plots || true
  kill -TERM "$tpid"; wait "$tpid" || true
  if [ -n "$loadpid" ]; then kill -TERM "$loadpid" 2>/dev/null || true; wait "$loadpid" 2>/dev/null || true; fi
}
log "real time: acs_task at 100 Hz for ${rt_seconds} s against acs_sim (unloaded)"
realtime unloaded $((base + 2)) 0
log "real time: the same with a busy loop on the other core"
realtime loaded $((base + 3)) 1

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
rt = {}
for label in ("unloaded", "loaded"):
    text = open(os.path.join(raw, f"rt.{label}.task.log")).read()
    m = re.search(r"wake-up lateness over (\d+) ticks: p50 (\d+) ns, p99 (\d+) ns, max (\d+) ns", text)
    h = re.search(r"heap in use \(mallinfo2, all threads\): after init (\d+) bytes, at exit (\d+) bytes", text)
    s = J(f"rt.{label}/summary.json").get("dds", {})
    rt[label] = {"ticks": int(m.group(1)), "p50_us": int(m.group(2)) / 1e3, "p99_us": int(m.group(3)) / 1e3,
                 "max_us": int(m.group(4)) / 1e3,
                 "cycle_slips": (s.get("task") or {}).get("cycle_slips"),
                 "rss_kib_after_start": int(open(os.path.join(raw, f"rt.{label}.rss_kib")).read().strip() or 0),
                 "heap_after_init_bytes": int(h.group(1)) if h else None,
                 "heap_at_exit_bytes": int(h.group(2)) if h else None}
res["realtime_100hz"] = rt
pl = open(os.path.join(raw, "probe.log")).read()
m = re.search(r"alloc_probe: allocations=(\d+) project=(\d+) cyclone=(\d+)", pl)
res["memory"] = {"rss_kib_after_start": rt["unloaded"]["rss_kib_after_start"],
                 "heap_after_init_bytes": rt["unloaded"]["heap_after_init_bytes"],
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
print(f"loopback lockstep: {lb['acs_task_cycles_per_s']:.0f} cycles/s; round trip p50/p99 acs_task {lb['acs_task_p50_us']:.1f}/{lb['acs_task_p99_us']:.1f} us, "
      f"raw DDS {lb['raw_dds_p50_us']:.1f}/{lb['raw_dds_p99_us']:.1f} us, ratio p50 {lb['ratio_p50']:.2f}")
for label, v in rt.items():
    print(f"real time 100 Hz {label:8s}: wake-up lateness p50 {v['p50_us']:.0f} us, p99 {v['p99_us']:.0f} us, max {v['max_us']:.0f} us "
          f"({v['ticks']} ticks, slips {v['cycle_slips']})")
mm = res["memory"]
print(f"memory: RSS after start {mm['rss_kib_after_start']} KiB, heap in use after init {mm['heap_after_init_bytes']} B, "
      f"control-thread allocations after warm-up {mm['control_thread_allocations_after_warmup']} "
      f"(project {mm['of_which_project']}, Cyclone {mm['of_which_cyclone']})")
aims = [
    ("Controller::step STABILIZE (paper's law, ground station) <= 1500 instructions",
     c["step_stabilize"]["instructions"] <= 1500, f"{c['step_stabilize']['instructions']:.0f}"),
    ("Controller::step STABILIZE (paper's law, ground station) <= 150 ns (quiet machine)",
     c["step_stabilize"]["ns"] <= 150, f"{c['step_stabilize']['ns']:.0f} ns"),
    ("paper's law at or below the Lyapunov law in instructions/step",
     c["step_stabilize"]["instructions"] <= c["step_stabilize_lyapunov"]["instructions"],
     f"{c['step_stabilize']['instructions']:.0f} vs {c['step_stabilize_lyapunov']['instructions']:.0f}"),
    ("analytic planner >= 10 000x faster than IPOPT (warm start)", r["speedup_warm"] >= 1e4,
     f"{r['speedup_warm']:.0f}x"),
    ("lockstep round trip p50 within 1.2x raw DDS", lb["ratio_p50"] <= 1.2, f"{lb['ratio_p50']:.2f}x"),
    ("p99 wake-up lateness under 500 us unloaded", rt["unloaded"]["p99_us"] < 500.0,
     f"{rt['unloaded']['p99_us']:.0f} us"),
    ("executive under 500 instructions per cycle beside the controller",
     ex["executive_instructions"] < 500,
     f"{ex['executive_instructions']:.0f} (with the in-memory bus's takes and writes {ex['executive_and_bus_instructions']:.0f})"),
    # 0.039 s: Example 1 in-process before the executive ran in it (38 404 simulated s per wall s,
    # the quiet-machine run of 2026-12-14); the aim is at most 1.5x that.
    ("Example 1 in-process within 1.5x of 0.039 s wall", res["simulator"]["example1_in_process_wall_s_median"] <= 1.5 * 0.039,
     f"{res['simulator']['example1_in_process_wall_s_median']:.3f} s"),
    ("zero allocations from the project's code after warm-up", mm["of_which_project"] == 0,
     f"{mm['of_which_project']}"),
]
res["aims"] = [{"aim": a, "met": bool(m), "measured": v} for a, m, v in aims]
json.dump(res, open(dst, "w"), indent=1)
for a, m, v in aims:
    print(f"aim {'met   ' if m else 'MISSED'} {a}: {v}")
print(f"machine: {res['machine']['cpu']}, {res['machine']['cores']} cores; build {build_s} s, measurements {run_s} s; "
      f"written {dst}")
PY
