#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Independent reference for the paper's Example 1 and Example 2 (issue 13, item 5).

Written from the paper's equations as corrected in docs/errata.md, without reading any of the
project's code or configuration: its own quaternion algebra (scalar first, Hamilton product),
its own RK4 integration of the spacecraft in the INERTIAL frame (Lambda_IB, Euler's equation,
two-body orbit), its own guidance (45)-(58), Theorem 1 (34)/(59) with the torque (33), and
Theorem 2's plan (67)-(73) with (64)-(66) and the tracking law (83). The torque is computed at
each control instant t_k = k * 0.1 s from the state there and held until t_{k+1} (what the
project's simulator does with ideal sensors and actuator).

Data (the paper's, and the project's choices where the paper gives none, docs/errata.md):
  J = diag(195, 121, 189) kg m^2; Lambda_IB(t0) and omega_BI_B(t0) = (0, 0.001, 0) rad/s;
  orbit a = 7028 km, e = 0.001, i = 1.439897 rad, RAAN = 1.523599 rad, argp = 0, M0 = 1.23 rad
  (inertial elements at t0), mu = 3.986005e14 m^3/s^2, two-body; station 45 N, 60 E, h = 0 on
  WGS84; Earth rate 7.292115e-5 rad/s, theta(t0) = 0; e_B the unit vector
  (0.25, 0.433012701892219, -0.866025403784439); gains k1 = 4e-4 1/s^2, k2 = 4e-2 1/s
  (Theorem 1), 3.6e-3 and 0.12 (Theorem 2 tracking); 10 Hz; torque limit 2 N m per axis,
  scaled as a whole. Example 2: q_B(t0), q_dot_B(t0) as printed, omega_BI_B(t0) =
  q_dot_B(t0) x q_B(t0), the target fixed in inertial space, t1 = 1000 s, q_B(t1) = e_B,
  q_dot_B(t1) = 0; after t1, Theorem 1 holds q_B(t1).

Usage: vector_motion_reference.py [--json FILE] [--example1-frame G|I] [--substeps N]
Prints Psi (deg), the torque (N m) and the spin q_B . omega_BI_B at the pin times.
"""
import argparse
import json
import math
import sys

import numpy as np

MU = 3.986005e14
EARTH_RATE = 7.292115e-5
DT = 0.1
J = np.diag([195.0, 121.0, 189.0])
J_INV = np.linalg.inv(J)
E_B = np.array([0.25, 0.433012701892219, -0.866025403784439])
LAMBDA0 = np.array([0.670900566645541, -0.077273729904976, -0.1628015368791540,
                    -0.719316939833235])
OMEGA0 = np.array([0.0, 0.001, 0.0])
Q0_EX2 = np.array([-0.162161484770419, 0.635129976541619, -0.755191078969618])
QD0_EX2 = np.array([0.296186315679564, -0.828484883752114, -0.760371266945204]) * 1e-4
K1_STAB, K2_STAB = 4.0e-4, 4.0e-2
K1_TRACK, K2_TRACK = 3.6e-3, 0.12
TORQUE_LIMIT = 2.0
T1_EX2 = 1000.0

PINS_EX1 = [0.0, 10.0, 50.0, 100.0, 200.0, 300.0, 500.0, 1000.0, 1500.0]
PINS_EX2 = [0.0, 100.0, 250.0, 500.0, 750.0, 999.9, 1000.0, 1000.1, 1100.0, 1500.0]


# ---- vectors and quaternions ([w, x, y, z], Hamilton product), written out --------------
def cross(a, b):
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def qmul(a, b):
    """(a0 + a)(b0 + b) = a0 b0 - a.b + a0 b + b0 a + a x b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + bw * ax + ay * bz - az * by,
                     aw * by + bw * ay + az * bx - ax * bz,
                     aw * bz + bw * az + ax * by - ay * bx])


def qconj(a):
    return np.array([a[0], -a[1], -a[2], -a[3]])


def to_body(lam_RB, v_R):
    """v_B = conj(Lambda_RB) o v_R o Lambda_RB."""
    return qmul(qmul(qconj(lam_RB), np.concatenate(([0.0], v_R))), lam_RB)[1:]


def to_ref(lam_RB, v_B):
    """v_R = Lambda_RB o v_B o conj(Lambda_RB)."""
    return qmul(qmul(lam_RB, np.concatenate(([0.0], v_B))), qconj(lam_RB))[1:]


def lambda_IG(t):
    th = EARTH_RATE * t
    return np.array([math.cos(th / 2), 0.0, 0.0, math.sin(th / 2)])


# ---- orbit and station --------------------------------------------------------------------
def kepler_to_state(a, e, inc, raan, argp, m0):
    E = m0
    for _ in range(30):
        E -= (E - e * math.sin(E) - m0) / (1 - e * math.cos(E))
    nu = 2 * math.atan2(math.sqrt(1 + e) * math.sin(E / 2), math.sqrt(1 - e) * math.cos(E / 2))
    p = a * (1 - e * e)
    r = p / (1 + e * math.cos(nu))
    r_pf = np.array([r * math.cos(nu), r * math.sin(nu), 0.0])
    v_pf = math.sqrt(MU / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])

    def rz(a_):
        c, s = math.cos(a_), math.sin(a_)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])

    def rx(a_):
        c, s = math.cos(a_), math.sin(a_)
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])

    R = rz(raan) @ rx(inc) @ rz(argp)
    return R @ r_pf, R @ v_pf


def station_G(lat_deg, lon_deg, h=0.0):
    a, f = 6378137.0, 1.0 / 298.257223563
    e2 = f * (2 - f)
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
    return np.array([(n + h) * math.cos(lat) * math.cos(lon),
                     (n + h) * math.cos(lat) * math.sin(lon),
                     (n * (1 - e2) + h) * math.sin(lat)])


S_G = station_G(45.0, 60.0)


# ---- unit vector of xi and its derivatives (Appendix A1, A2 corrected) -------------------
def unit_motion(xi, xi_d, xi_dd):
    d = np.linalg.norm(xi)
    q = xi / d
    d_dot = q @ xi_d
    q_d = -cross(q, cross(q, xi_d / d))
    q_dd = -cross(q, cross(q, xi_dd / d - 2 * d_dot / d ** 2 * xi_d)) - (q_d @ q_d) * q
    return q, q_d, q_dd


# ---- plant ------------------------------------------------------------------------------
def deriv(x, M):
    lam, w, r, v = x[0:4], x[4:7], x[7:10], x[10:13]
    dlam = 0.5 * qmul(lam, np.concatenate(([0.0], w)))
    dw = J_INV @ (M - cross(w, J @ w))
    dv = -MU * r / np.linalg.norm(r) ** 3
    return np.concatenate((dlam, dw, v, dv))


def rk4(x, M, dt, n):
    h = dt / n
    for _ in range(n):
        k1 = deriv(x, M)
        k2 = deriv(x + 0.5 * h * k1, M)
        k3 = deriv(x + 0.5 * h * k2, M)
        k4 = deriv(x + h * k3, M)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    x[0:4] /= np.linalg.norm(x[0:4])
    return x


def limit(M):
    s = min(1.0, min(TORQUE_LIMIT / abs(m) for m in M if m != 0.0) if np.any(M) else 1.0)
    return M * s, s < 1.0


def angle(a, b):
    return math.atan2(np.linalg.norm(cross(a, b)), a @ b)


# ---- Example 1: Theorem 1 with the ground station --------------------------------------
def example1_state(x, t, frame):
    """q_B, q_dot_B, p (23) and the frame terms of (33) for R = G (the project's) or R = I."""
    lam_IB, w_BI, r_I, v_I = x[0:4], x[4:7], x[7:10], x[10:13]
    w_e = np.array([0.0, 0.0, EARTH_RATE])
    if frame == "G":
        lam_IG = lambda_IG(t)
        lam_GB = qmul(qconj(lam_IG), lam_IB)         # Lambda_GB = Lambda_GI o Lambda_IB
        r_G = to_body(lam_IG, r_I)                    # navigation in G
        v_G = to_body(lam_IG, v_I - cross(w_e, r_I))
        a_G = -MU * r_G / np.linalg.norm(r_G) ** 3 - cross(w_e, cross(w_e, r_G)) \
            - 2 * cross(w_e, v_G)                  # (48) corrected
        q_G, q_G_d, q_G_dd = unit_motion(S_G - r_G, -v_G, -a_G)  # (45)-(47), (56)-(58)
        q_B = to_body(lam_GB, q_G)
        qt_d = to_body(lam_GB, q_G_d)                 # (51)
        qt_dd = to_body(lam_GB, q_G_dd)               # (55)
        w_RI_B = to_body(lam_GB, w_e)
    else:  # R = I: the line of sight and its derivatives taken in inertial space
        lam_IG = lambda_IG(t)
        s_I = to_ref(lam_IG, S_G)
        a_I = -MU * r_I / np.linalg.norm(r_I) ** 3
        q_I, q_I_d, q_I_dd = unit_motion(s_I - r_I, cross(w_e, s_I) - v_I,
                                         cross(w_e, cross(w_e, s_I)) - a_I)
        q_B = to_body(lam_IB, q_I)
        qt_d = to_body(lam_IB, q_I_d)
        qt_dd = to_body(lam_IB, q_I_dd)
        w_RI_B = np.zeros(3)
    w_BR = w_BI - w_RI_B
    q_B_d = -cross(w_BR, q_B) + qt_d                       # (20)
    p = -cross(w_BR, q_B_d + qt_d) + qt_dd                 # (23)
    return q_B, q_B_d, p, w_RI_B, w_BR


def torque_33(w_BI, q_B, mu, p, w_RI_B, w_BR):
    """(33) with a frame R turning at a constant rate (its mapped derivative is zero)."""
    return cross(w_BI, J @ w_BI) + J @ cross(w_RI_B, w_BR) - J @ cross(q_B, mu - p)


def run_example1(frame="G", substeps=2, duration=1500.0):
    r0, v0 = kepler_to_state(7028.0e3, 0.001, 1.439897, 1.523599, 0.0, 1.23)
    x = np.concatenate((LAMBDA0 / np.linalg.norm(LAMBDA0), OMEGA0, r0, v0))
    n = int(round(duration / DT))
    pins = {int(round(t / DT)): t for t in PINS_EX1}
    out, sat = [], 0
    for k in range(n + 1):
        t = k / 10.0
        q_B, q_B_d, p, w_RI_B, w_BR = example1_state(x, t, frame)
        psi = angle(q_B, E_B)
        assert psi < math.radians(170.0), "antipodal cone: not modelled here"
        mu = -K1_STAB * (q_B - E_B) - K2_STAB * q_B_d           # (34)/(59)
        M, s = limit(torque_33(x[4:7], q_B, mu, p, w_RI_B, w_BR))
        sat += s
        if k in pins:
            out.append({"t_s": pins[k], "psi_deg": math.degrees(psi), "torque_Nm": M.tolist(),
                        "spin_BI_rad_s": float(q_B @ x[4:7])})
        if k < n:
            x = rk4(x, M, DT, substeps)
    return {"example": "example1", "frame": frame, "saturated_steps": sat, "pins": out}


# ---- Example 2: Theorem 2 towards a direction fixed in inertial space ------------------
class Plan:
    """(67)-(73), (73) with /6; q_hat, its rate and u_hat by (64)-(66), (66) corrected."""

    def __init__(self, t0, t1, q0, qd0, q1, qd1):
        T = t1 - t0
        y1 = q1 - q0 - qd0 * T                                   # (70)
        y2 = qd1 - qd0                                           # (71)
        self.c1 = 6 / T ** 2 * y2 - 12 / T ** 3 * y1             # (68)
        self.c2 = self.c1 * T / 2 - y2 / T                       # (69)
        self.t0, self.t1, self.q0, self.qd0 = t0, t1, q0, qd0

    def at(self, t):
        s = t - self.t0
        tau = self.c1 * s - self.c2                                              # (67)
        xd = self.qd0 + self.c1 * s ** 2 / 2 - self.c2 * s                       # (72)
        x = self.q0 + self.qd0 * s + self.c1 * s ** 3 / 6 - self.c2 * s ** 2 / 2  # (73)
        d = np.linalg.norm(x)
        qh = x / d                                                               # (64)
        d_dot = qh @ xd
        qh_d = -cross(qh, cross(qh, xd / d))                               # (65)
        uh = -cross(qh, cross(qh, tau / d - 2 * d_dot / d ** 2 * xd)) - (qh_d @ qh_d) * qh
        return qh, qh_d, uh, d


def run_example2(substeps=2, duration=1500.0):
    r0, v0 = kepler_to_state(7028.0e3, 0.001, 1.439897, 1.523599, 0.0, 1.23)
    lam0 = LAMBDA0 / np.linalg.norm(LAMBDA0)
    q_I = to_ref(lam0, Q0_EX2)
    q_I /= np.linalg.norm(q_I)
    x = np.concatenate((lam0, cross(QD0_EX2, Q0_EX2), r0, v0))
    n = int(round(duration / DT))
    pins = {int(round(t / DT)): t for t in PINS_EX2}
    out, sat, plan, delta_min = [], 0, None, 1e300
    q1 = E_B / np.linalg.norm(E_B)
    for k in range(n + 1):
        t = k / 10.0
        w = x[4:7]
        q_B = to_body(x[0:4], q_I)
        q_B_d = -cross(w, q_B)                 # (20), R = I, q_I fixed
        p = -cross(w, q_B_d)                   # (23)
        if plan is None:
            plan = Plan(t, T1_EX2, q_B, q_B_d, q1, np.zeros(3))
            delta_min = min(plan.at(s)[3] for s in np.linspace(t, T1_EX2, 2001))
            assert delta_min > 0.2, "a via point would be needed"
        if t < T1_EX2:                            # the plan for t < t1 only
            qh, qh_d, uh, _ = plan.at(t)
            mu = -K1_TRACK * (q_B - qh) - K2_TRACK * (q_B_d - qh_d) + uh     # (83)
        else:                                     # hold q_B(t1) with Theorem 1
            mu = -K1_STAB * (q_B - q1) - K2_STAB * q_B_d
        M, s = limit(cross(w, J @ w) - J @ cross(q_B, mu - p))         # (33), R = I
        sat += s
        if k in pins:
            out.append({"t_s": pins[k], "psi_deg": math.degrees(angle(q_B, q1)),
                        "torque_Nm": M.tolist(), "spin_BI_rad_s": float(q_B @ w)})
        if k < n:
            x = rk4(x, M, DT, substeps)
    return {"example": "example2", "frame": "I", "saturated_steps": sat,
            "delta_min": float(delta_min), "pins": out}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the pins to this file")
    ap.add_argument("--example1-frame", choices=["G", "I"], default="G",
                    help="reference frame R of (31) for Example 1 (the project uses G)")
    ap.add_argument("--substeps", type=int, default=2, help="RK4 steps per control period")
    ap.add_argument("--only", choices=["example1", "example2"])
    a = ap.parse_args(argv)
    results = []
    if a.only in (None, "example1"):
        results.append(run_example1(a.example1_frame, a.substeps))
    if a.only in (None, "example2"):
        results.append(run_example2(a.substeps))
    for r in results:
        print(f"{r['example']} (R = {r['frame']}, saturated steps {r['saturated_steps']})")
        print(f"  {'t_s':>7} {'psi_deg':>22} {'torque_B_Nm':>70} {'q_B.omega_BI':>22}")
        for p in r["pins"]:
            m = " ".join(f"{v:+.15e}" for v in p["torque_Nm"])
            print(f"  {p['t_s']:7.1f} {p['psi_deg']:22.15e} {m:>70} {p['spin_BI_rad_s']:+22.15e}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
