// SPDX-License-Identifier: Apache-2.0
// Downstream consumer of the installed acs package (find_package(acs) -> acs::core), or of
// the source tree through add_subdirectory (tests/downstream/subdir). Configures a
// Controller with the paper's Example 1 (config/acs.toml's values, written out as
// tests/target/vector_cases.hpp's case_params(kExample1) does), runs one Controller::step
// and compares the result with the pinned expected outputs.
//
// The inputs and expected outputs are step 0 of the case "stabilize_ground_station" in
// tests/target/vectors.inc (written by tests/target/gen_vectors.cpp from the host core, and
// replayed on the host and on the Cortex-M7 by the target tests), copied here as hexadecimal
// literals so the inputs are bit-identical. Agreement rule: vector_cases.hpp's, i.e. each
// torque component within 1e-12 * max|expected| + 1e-15 N·m, psi within 1e-12 relative, mode,
// status and pointing flag exact.
//
// Usage: acs_downstream [--perturb]
//   --perturb  configure the stabilization gain k1 0.1 % off, so the torque must NOT match:
//              exits 0 only if the check reports the mismatch (proves the check can fail).
// Exit status: 0 agreement (or, with --perturb, the expected disagreement), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "acs/controller.hpp"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

acs::ControllerParams example1_params() {
  acs::ControllerParams p;
  p.J_B = acs::Vec3(195.0, 121.0, 189.0).asDiagonal();  // kg m^2
  p.e_B = acs::Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.stabilization.k1 = acs::Vec3::Constant(4.0e-4);
  p.stabilization.k2 = acs::Vec3::Constant(4.0e-2);
  p.tracking.k1 = acs::Vec3::Constant(3.6e-3);
  p.tracking.k2 = acs::Vec3::Constant(1.2e-1);
  p.torque_limit_B_Nm = acs::Vec3::Constant(2.0);
  p.safe_rate_gain_per_s = 0.05;
  p.guidance.kind = acs::GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  return p;
}

// tests/target/vectors.inc, kVectorSteps[0] (t = 0, STABILIZE, omega/attitude/nav valid).
acs::ControllerInputs step0_inputs() {
  acs::ControllerInputs in;
  in.t_ns = 0;
  in.omega_BI_B = acs::Vec3(0x0p+0, 0x1.0624dd2f1a9fcp-10, 0x0p+0);
  in.lambda_IB = acs::Quat(0x1.57804771388f2p-1, -0x1.3c8360ec824a4p-4, -0x1.4d6ae4651377p-3,
                           -0x1.704a4f5815c85p-1);
  in.q_B_meas = acs::Vec3(0x0p+0, 0x0p+0, 0x1p+0);
  in.r_G_m = acs::Vec3(-0x1.6f92a78674e36p+19, 0x1.2367ec63c0d8ep+21, 0x1.90d39ff94e273p+22);
  in.v_G_m_s = acs::Vec3(-0x1.e8fc947950c0ap+8, -0x1.b6b9717ce18d1p+12, 0x1.37f39720334a7p+11);
  in.omega_valid = true;
  in.attitude_valid = true;
  in.q_B_valid = false;
  in.nav_valid = true;
  return in;
}

constexpr double kTorque_Nm[3] = {0x1.b6721f10d46cbp-6, 0x1.04baf2559e16p-5,
                                  0x1.44517703a0bb7p-5};
constexpr double kPsi_rad = 0x1.05e868cd8c66p+0;
constexpr double kTolerance = 1e-12;
constexpr double kTorqueFloor_Nm = 1e-15;

}  // namespace

int main(int argc, char** argv) {
  bool perturb = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--perturb") == 0) {
      perturb = true;
    } else {
      std::fprintf(stderr, "usage: %s [--perturb]\n", argv[0]);
      return 2;
    }
  }

  acs::ControllerParams p = example1_params();
  if (perturb) p.stabilization.k1 *= 1.001;
  acs::Controller ctl;
  const acs::ValidationResult v = ctl.configure(p);
  if (v.status != acs::Status::kOk) {
    std::printf("FAIL: configure: %s (%s)\n", acs::to_string(v.status), v.field);
    return 1;
  }
  acs::ControllerOutputs out;
  const acs::Status st = ctl.step(step0_inputs(), out);

  double scale = 0.0, diff = 0.0;
  for (int i = 0; i < 3; ++i) {
    scale = std::fmax(scale, std::fabs(kTorque_Nm[i]));
    const double d = std::fabs(out.torque_B_Nm[i] - kTorque_Nm[i]);
    diff = std::isfinite(d) ? std::fmax(diff, d) : INFINITY;
  }
  const double limit = kTolerance * scale + kTorqueFloor_Nm;
  const double psi_err = std::fabs(out.psi_rad - kPsi_rad) / std::fmax(std::fabs(kPsi_rad), 1.0);
  const bool ok = st == acs::Status::kOk && out.status == acs::Status::kOk &&
                  out.mode == acs::Mode::kStabilize && out.pointing_valid && diff <= limit &&
                  psi_err <= kTolerance;

  std::printf("torque_B = [%.17g, %.17g, %.17g] N m\n", out.torque_B_Nm[0], out.torque_B_Nm[1],
              out.torque_B_Nm[2]);
  std::printf("expected = [%.17g, %.17g, %.17g] N m\n", kTorque_Nm[0], kTorque_Nm[1],
              kTorque_Nm[2]);
  std::printf("max |diff| %.3g N m (limit %.3g), psi %.17g rad (rel err %.3g), mode %s, "
              "status %s\n",
              diff, limit, out.psi_rad, psi_err, acs::to_string(out.mode),
              acs::to_string(out.status));
  if (perturb) {
    std::printf(ok ? "FAIL: perturbed gains still match: the check cannot fail\n"
                   : "OK: perturbed gains detected (as expected)\n");
    return ok ? 1 : 0;
  }
  std::printf(ok ? "OK: Controller::step agrees with tests/target/vectors.inc step 0\n"
                 : "FAIL: Controller::step disagrees with tests/target/vectors.inc step 0\n");
  return ok ? 0 : 1;
}
