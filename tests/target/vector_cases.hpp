// SPDX-License-Identifier: Apache-2.0
// Test vectors for Controller::step, shared by three programs:
//   gen_vectors        (host)       writes vectors.inc: inputs and the host core's outputs;
//   test_vectors_host  (host, ctest) replays vectors.inc through the host core;
//   acs_target_vectors (Cortex-M7, ctest under qemu-system-arm) replays it on the target.
// A case is a fresh Controller configured with one of the parameter sets below, then the
// steps in order; a step may carry a command applied just before it. Doubles are stored as
// hexadecimal literals, so every program starts from bit-identical inputs.
//
// Agreement: mode, status and the output flags exactly; each component of torque_B_Nm and
// torque_unlimited_B_Nm within 1e-12 of the vector's largest component plus 1e-15 N·m
// (|Δ_i| <= 1e-12 ‖τ‖∞ + 1e-15 N·m); psi_rad within 1e-12 relative (absolute below 1 rad).
// Why the absolute floor: the results are not bit-identical across targets. GCC contracts
// a*b+c into FMA instructions in C++ on Arm (-ffp-contract=fast is its default outside ISO C;
// x86-64's baseline has no FMA), and Eigen sums small reductions in SSE2/NEON packets on
// x86-64/aarch64 but in scalar order on the Cortex-M7. Both are rounding-level differences
// in intermediate terms; where those terms cancel — the REORIENT hold after t1, where the
// torque is ~2e-7 N·m — they reach ~5e-11 relative (~1e-17 N·m absolute). Without FMA on the
// M7 and without Eigen vectorization on the host the torques agree bit for bit.
//
// Flight-style code (no heap, no exceptions, no I/O): it runs on bare metal.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "acs/controller.hpp"

namespace acs::target {

enum class ParamSet : std::uint8_t {
  kExample1 = 0,     // Example 1: ground-station guidance, config/acs.toml's gains and limits
  kExample2 = 1,     // Example 2: inertial target direction (REORIENT)
  kSafeLimited = 2,  // Example 1 with a low torque limit, so that SAFE damping saturates
};

enum class Command : std::uint8_t {
  kNone = 0,
  kReorientExample2 = 1,  // request_reorient(1000 s, Example 2's q_B(t1), 0)
  kSafe = 2,              // request_mode(SAFE)
  kStabilize = 3,         // request_mode(STABILIZE)
};

// Input validity flags (VectorStep::valid) and output flags (VectorStep::out_flags).
inline constexpr std::uint8_t kOmegaValid = 1, kAttitudeValid = 2, kQbValid = 4, kNavValid = 8;
inline constexpr std::uint8_t kSaturated = 1, kPointingValid = 2, kPlanActive = 4;

struct VectorStep {
  // Inputs.
  std::int64_t t_ns;
  double omega_BI_B[3];
  double lambda_IB[4];  // w, x, y, z
  double q_B_meas[3];
  double r_G_m[3];
  double v_G_m_s[3];
  std::uint8_t valid;
  Command command;
  // Expected outputs (host core).
  double torque_B_Nm[3];
  double torque_unlimited_B_Nm[3];
  double psi_rad;
  Mode mode;
  Status status;
  std::uint8_t out_flags;
};

struct VectorCase {
  const char* name;
  ParamSet params;
  std::uint16_t first;  // index of the first step in the step table
  std::uint16_t count;
};

inline constexpr double kTolerance = 1e-12;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline ControllerParams case_params(ParamSet set) noexcept {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.stabilization.k1 = Vec3::Constant(4.0e-4);
  p.stabilization.k2 = Vec3::Constant(4.0e-2);
  p.tracking.k1 = Vec3::Constant(3.6e-3);
  p.tracking.k2 = Vec3::Constant(1.2e-1);
  p.torque_limit_B_Nm = Vec3::Constant(2.0);
  p.safe_rate_gain_per_s = 0.05;
  p.guidance.kind = GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  switch (set) {
    case ParamSet::kExample1:
      break;
    case ParamSet::kExample2:
      p.guidance.kind = GuidanceKind::kInertialDirection;
      p.guidance.q_I = Vec3(0.3, -0.5, 0.812403840463596);
      break;
    case ParamSet::kSafeLimited:
      p.torque_limit_B_Nm = Vec3(0.05, 0.04, 0.03);
      break;
  }
  return p;
}

// Example 2's terminal conditions.
inline constexpr double kExample2T1_s = 1000.0;
inline Vec3 example2_q_B_t1() noexcept { return Vec3(0.25, 0.433012701892219, -0.866025403784439); }

inline Status apply_command(Controller& c, Command cmd) noexcept {
  switch (cmd) {
    case Command::kNone: return Status::kOk;
    case Command::kReorientExample2:
      return c.request_reorient(kExample2T1_s, example2_q_B_t1(), Vec3::Zero());
    case Command::kSafe: return c.request_mode(Mode::kSafe);
    case Command::kStabilize: return c.request_mode(Mode::kStabilize);
  }
  return Status::kBadMode;
}

inline ControllerInputs to_inputs(const VectorStep& s) noexcept {
  ControllerInputs in;
  in.t_ns = s.t_ns;
  in.omega_BI_B = Vec3(s.omega_BI_B[0], s.omega_BI_B[1], s.omega_BI_B[2]);
  in.lambda_IB = Quat(s.lambda_IB[0], s.lambda_IB[1], s.lambda_IB[2], s.lambda_IB[3]);
  in.q_B_meas = Vec3(s.q_B_meas[0], s.q_B_meas[1], s.q_B_meas[2]);
  in.r_G_m = Vec3(s.r_G_m[0], s.r_G_m[1], s.r_G_m[2]);
  in.v_G_m_s = Vec3(s.v_G_m_s[0], s.v_G_m_s[1], s.v_G_m_s[2]);
  in.omega_valid = (s.valid & kOmegaValid) != 0;
  in.attitude_valid = (s.valid & kAttitudeValid) != 0;
  in.q_B_valid = (s.valid & kQbValid) != 0;
  in.nav_valid = (s.valid & kNavValid) != 0;
  return in;
}

inline std::uint8_t out_flags(const ControllerOutputs& out) noexcept {
  return static_cast<std::uint8_t>((out.saturated ? kSaturated : 0) |
                                   (out.pointing_valid ? kPointingValid : 0) |
                                   (out.plan_active ? kPlanActive : 0));
}

inline constexpr double kTorqueFloor_Nm = 1e-15;

struct TorqueDiff {
  double abs = 0.0;    // max_i |Δ_i| (N·m)
  double rel = 0.0;    // max_i |Δ_i| / ‖expected‖∞ (0 when equal, +inf against a zero vector)
  double ratio = 0.0;  // max_i |Δ_i| / (kTolerance ‖expected‖∞ + kTorqueFloor_Nm): <= 1 passes
};

inline TorqueDiff torque_diff(const Vec3& got, const double (&want)[3]) noexcept {
  double scale = 0.0;
  double diff = 0.0;
  for (int i = 0; i < 3; ++i) {
    scale = std::fmax(scale, std::fabs(want[i]));
    const double d = std::fabs(got[i] - want[i]);
    diff = std::isfinite(d) ? std::fmax(diff, d) : kInf;
  }
  TorqueDiff t;
  t.abs = diff;
  t.rel = diff == 0.0 ? 0.0 : (scale > 0.0 ? diff / scale : kInf);
  t.ratio = diff / (kTolerance * scale + kTorqueFloor_Nm);
  return t;
}

inline TorqueDiff worst(const TorqueDiff& a, const TorqueDiff& b) noexcept {
  TorqueDiff w;
  w.abs = std::fmax(a.abs, b.abs);
  w.rel = std::fmax(a.rel, b.rel);
  w.ratio = std::fmax(a.ratio, b.ratio);
  return w;
}

inline double scalar_rel_error(double got, double want) noexcept {
  const double d = std::fabs(got - want);
  if (d == 0.0) return 0.0;
  if (!std::isfinite(d)) return kInf;
  return d / std::fmax(std::fabs(want), 1.0);
}

struct StepResult {
  bool ok = true;
  TorqueDiff torque{};         // worst of torque_B_Nm and torque_unlimited_B_Nm
  double psi_err = 0.0;
  ControllerOutputs out{};
};

inline StepResult check_step(const VectorStep& s, const ControllerOutputs& out) noexcept {
  StepResult r;
  r.out = out;
  r.torque = worst(torque_diff(out.torque_B_Nm, s.torque_B_Nm),
                   torque_diff(out.torque_unlimited_B_Nm, s.torque_unlimited_B_Nm));
  r.psi_err = scalar_rel_error(out.psi_rad, s.psi_rad);
  r.ok = out.mode == s.mode && out.status == s.status && out_flags(out) == s.out_flags &&
         r.torque.ratio <= 1.0 && r.psi_err <= kTolerance;
  return r;
}

// Replays every case. `report(case, step index in the case, step, result)` is called for each
// step (it prints mismatches); `timer(case, step index, start)` is called with start = true
// just before and false just after each Controller::step (the target counts instructions
// there; it may do nothing).
// Returns the number of steps that do not agree.
template <typename Report, typename Timer>
unsigned run_cases(const VectorCase* cases, unsigned n_cases, const VectorStep* steps,
                   Report&& report, Timer&& timer) noexcept {
  unsigned failed = 0;
  for (unsigned c = 0; c < n_cases; ++c) {
    const VectorCase& vc = cases[c];
    Controller ctl;
    if (ctl.configure(case_params(vc.params)).status != Status::kOk) {
      failed += vc.count;
      continue;
    }
    for (unsigned i = 0; i < vc.count; ++i) {
      const VectorStep& s = steps[vc.first + i];
      (void)apply_command(ctl, s.command);
      const ControllerInputs in = to_inputs(s);
      ControllerOutputs out;
      timer(vc, i, true);
      (void)ctl.step(in, out);
      timer(vc, i, false);
      const StepResult r = check_step(s, out);
      if (!r.ok) ++failed;
      report(vc, i, s, r);
    }
  }
  return failed;
}

}  // namespace acs::target
