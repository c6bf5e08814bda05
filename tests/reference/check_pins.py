#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Trajectory pins: the project's closed loop against the independent reference.

Runs tests/reference/vector_motion_reference.py (numpy, written from the paper's equations)
and the project's simulator (acs_sim, the flight controller in process, the scenario files in
config/scenarios/) for the same example, and compares Psi and the torque at the reference's
pin times. Exit status 0 when every pin agrees within the tolerances below, 1 otherwise.

Tolerances (per pin; "ref" is the reference's value):
  |Psi_sim - Psi_ref|  <= 1e-8 * Psi_ref + 1e-11 deg
  |M_sim - M_ref|      <= 1e-8 * |M_ref| + 1e-14 N m   (Euclidean norm over the three axes)
Why: both sides fly the same discrete loop (the torque from the state at t_k, held until
t_{k+1}), so they differ only by integration error and rounding. The reference's RK4 agrees
with itself at 1, 2 and 4 steps per 0.1 s period to 2.3e-13 deg in Psi and 5e-16 N m in the
torque (rounding, not truncation); the simulator's Fehlberg 7(8) runs at 1e-12 tolerances.
Measured (x86-64, RelWithDebInfo): |dPsi| <= 4.6e-13 deg and |dM| <= 5.4e-16 N m at every pin,
1.1e-11 relative where Psi is not small. The floors (1e-11 deg, 1e-14 N m) are 20x that
rounding; the relative part, 1e-8, is six orders below what a change of the law does: with
the reference modified, a 1 % larger k2 in Example 1 moves Psi at some pin by 0.6 relative,
a 1 % larger tracking k1 in Example 2 by 1.2e-2, R = I instead of G in (31) for Example 1 by
5e-2 (and the torque by 0.28), the printed (73) or (75) in Example 2 by 1e4 or more.

Usage: check_pins.py --sim PATH/acs_sim --source-dir DIR --work-dir DIR --example example1|example2
"""
import argparse
import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vector_motion_reference as ref  # noqa: E402

PSI_REL, PSI_ABS_DEG = 1e-8, 1e-11
TORQUE_REL, TORQUE_ABS_NM = 1e-8, 1e-14


def run_sim(sim, scenario, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    cmd = [sim, "--scenario", scenario, "--out", out_dir, "--no-plots", "--quiet"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(" ".join(cmd), "failed:\n", r.stdout)
        sys.exit(1)
    rows = {}
    with open(os.path.join(out_dir, "telemetry.csv"), newline="") as f:
        for row in csv.DictReader(f):
            rows[int(row["step"])] = row
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--example", choices=["example1", "example2"], required=True)
    a = ap.parse_args()

    reference = ref.run_example1() if a.example == "example1" else ref.run_example2()
    scenario = os.path.join(a.source_dir, "config", "scenarios", a.example + ".toml")
    rows = run_sim(a.sim, scenario, os.path.join(a.work_dir, a.example))

    print(f"{a.example}: acs_sim --scenario config/scenarios/{a.example}.toml against "
          f"tests/reference/vector_motion_reference.py")
    print(f"  tolerances: psi {PSI_REL:g} rel + {PSI_ABS_DEG:g} deg; torque {TORQUE_REL:g} rel "
          f"+ {TORQUE_ABS_NM:g} N m")
    print(f"  {'t_s':>7} {'psi_ref_deg':>22} {'psi_sim_deg':>22} {'dpsi/tol':>9} "
          f"{'|M_ref|_Nm':>12} {'|dM|_Nm':>10} {'dM/tol':>8}")
    failures, max_dpsi, max_dm = 0, 0.0, 0.0
    for pin in reference["pins"]:
        step = int(round(pin["t_s"] / ref.DT))
        row = rows.get(step)
        if row is None or abs(float(row["t_s"]) - pin["t_s"]) > 1e-6:
            print(f"  {pin['t_s']:7.1f} missing in telemetry.csv")
            failures += 1
            continue
        psi_sim = float(row["psi_deg"])
        m_sim = [float(row["torque_B_" + c]) for c in "xyz"]
        m_ref = pin["torque_Nm"]
        dpsi = abs(psi_sim - pin["psi_deg"])
        psi_tol = PSI_REL * pin["psi_deg"] + PSI_ABS_DEG
        m_ref_norm = math.sqrt(sum(v * v for v in m_ref))
        dm = math.sqrt(sum((s - r) ** 2 for s, r in zip(m_sim, m_ref)))
        m_tol = TORQUE_REL * m_ref_norm + TORQUE_ABS_NM
        max_dpsi, max_dm = max(max_dpsi, dpsi), max(max_dm, dm)
        ok = dpsi <= psi_tol and dm <= m_tol
        failures += not ok
        print(f"  {pin['t_s']:7.1f} {pin['psi_deg']:22.15e} {psi_sim:22.15e} {dpsi / psi_tol:9.2e} "
              f"{m_ref_norm:12.5e} {dm:10.3e} {dm / m_tol:8.2e}{'' if ok else '  FAIL'}")
    print(f"  largest differences: |dpsi| {max_dpsi:.2e} deg, |dM| {max_dm:.2e} N m")
    print(f"{a.example}: {len(reference['pins']) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
